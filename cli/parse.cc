#include "cli/parse.h"

#include <iostream>

#include "cli/exit_codes.h"
#include "cli/output.h"
#include "compiler/suggest.h"

namespace r3dm::cli {

namespace {

std::vector<std::string>* g_sink = nullptr;

std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  }
  return names;
}

// "unknown option '--jsn', did you mean '--json'?" for each argument CLI11 did not place.
bool report_extras(const CLI::App& app) {
  const std::vector<std::string> extras = app.remaining();
  if (extras.empty()) return false;
  const std::vector<std::string> names = option_names(app);
  for (const std::string& a : extras) {
    if (a.size() > 1 && a[0] == '-') {
      const std::string flag = a.substr(0, a.find('='));
      const std::string guess = suggest(flag, names);
      std::cerr << app.get_name() << ": unknown option '" << flag << "'"
                << (guess.empty() ? "" : ", did you mean '" + guess + "'?") << "\n";
    } else {
      std::cerr << app.get_name() << ": unexpected argument '" << a << "'\n";
    }
  }
  std::cerr << "run '" << app.get_name() << " --help' for usage\n";
  return true;
}

}  // namespace

void collect_options(std::vector<std::string>* sink) { g_sink = sink; }

int parse(CLI::App& app, int argc, char** argv) {
  bool q = false, v = false, progress = false;
  app.add_flag("-q,--quiet", q, "print nothing but errors");
  app.add_flag("-v,--verbose", v, "more detail, including OpenSceneGraph's own notices");
  app.add_flag("--progress", progress, "draw the progress bar even when stderr is not a terminal");
  if (g_sink) {
    *g_sink = option_names(app);
    return exit_code::kOk;
  }
  app.allow_extras();  // unknown arguments are reported below, with a suggestion
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return exit_code::kOk;
  } catch (const CLI::ParseError& e) {
    if (!report_extras(app))
      std::cerr << app.get_name() << ": " << e.what() << "\n"
                << "run '" << app.get_name() << " --help' for usage\n";
    return exit_code::kUsage;
  }
  if (report_extras(app)) return exit_code::kUsage;
  if (q) output().verbosity = 0;
  if (v) output().verbosity = 2;
  if (progress) output().force_progress = true;
  return -1;
}

}  // namespace r3dm::cli
