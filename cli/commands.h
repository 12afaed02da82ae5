#pragma once
// The subcommands. Each parses its own options and calls into the core library; no logic here.
#include <optional>
#include <string>

namespace r3dm {
struct Manifest;
struct Plan;
struct SyntaxTree;
}  // namespace r3dm

namespace r3dm::cli {

int synth(int argc, char** argv);
int inspect(int argc, char** argv);
int demo(int argc, char** argv);
int validate(int argc, char** argv);
int fmt(int argc, char** argv);
int schema(int argc, char** argv);
int plan(int argc, char** argv);
int build(int argc, char** argv);
int explain(int argc, char** argv);
int merge(int argc, char** argv);
int snapshot(int argc, char** argv);
int select(int argc, char** argv);
int extract(int argc, char** argv);
int view(int argc, char** argv);
int diff(int argc, char** argv);
int compare(int argc, char** argv);

// The dataset a manifest is planned against: `given` (--dataset), else its 'dataset' key.
std::string dataset_for(const Manifest& m, const std::string& given);

// plan --out: resolves and writes the reviewed plan (every input's content hash) to `out`.
int write_reviewed_plan(const std::string& file, const std::string& dataset, bool outside,
                        const std::string& out);
// build --plan: -1 with `plan` set when the manifest (`file`, default the plan's) resolves now
// from exactly the reviewed inputs; else prints what changed and returns the exit status.
int load_reviewed_plan(const std::string& plan_file, std::string file, std::string dataset,
                       bool outside, std::optional<Plan>& plan);

// Loads and validates a manifest and resolves it against its dataset, printing diagnostics; -1
// with `plan` set, or the exit status. With `tree`, the manifest's syntax tree is kept there and
// `*dataset_used` is the dataset folder it was resolved against.
int load_and_resolve(const char* command, const std::string& file, const std::string& dataset,
                     bool outside, std::optional<Plan>& plan, SyntaxTree* tree = nullptr,
                     std::string* dataset_used = nullptr);

// Opens `dir` as a dataset; -1 when it is one, else prints why and returns kRuntime: a missing
// or wrong dataset is the same exit status from every command.
int check_dataset(const char* command, const std::string& dir);

}  // namespace r3dm::cli
