#pragma once
// The subcommands. Each parses its own options and calls into the core library; no logic here.
#include <string>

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

// Opens `dir` as a dataset; -1 when it is one, else prints why and returns kRuntime: a missing
// or wrong dataset is the same exit status from every command.
int check_dataset(const char* command, const std::string& dir);

}  // namespace r3dm::cli
