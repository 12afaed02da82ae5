#include "cli/output.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <osg/Notify>

namespace r3dm::cli {

Output& output() {
  static Output o;
  return o;
}

void say(const char* format, ...) {
  if (quiet()) return;
  va_list ap;
  va_start(ap, format);
  std::vfprintf(stdout, format, ap);
  va_end(ap);
}

void detail(const char* format, ...) {
  if (!verbose()) return;
  va_list ap;
  va_start(ap, format);
  std::vfprintf(stderr, format, ap);
  va_end(ap);
}

std::string rendered(const Diagnostics& d) {
  if (!quiet()) return d.render();
  Diagnostics errors;
  bool keep = false;
  for (const Diagnostic& x : d.all()) {
    if (x.severity != Severity::kNote) keep = x.severity == Severity::kError;
    if (!keep) continue;
    if (x.severity == Severity::kError)
      errors.error(x.loc, x.message);
    else
      errors.note(x.loc, x.message);
  }
  return errors.render();
}

namespace {

// OSG's plugins report on stdout and stderr at every level (e.g. osgdb_obj's "Obj unable to
// find material ''"): kept off the user's screen unless -v asks for them.
class NoticeRouter : public osg::NotifyHandler {
 public:
  void notify(osg::NotifySeverity, const char* message) override {
    std::string m = message ? message : "";
    while (!m.empty() && (m.back() == '\n' || m.back() == '\r' || m.back() == ' ')) m.pop_back();
    if (!m.empty()) detail("osg: %s\n", m.c_str());
  }
};

}  // namespace

void route_osg_notices() {
  osg::setNotifyHandler(new NoticeRouter);
  if (!std::getenv("OSG_NOTIFY_LEVEL")) osg::setNotifyLevel(osg::NOTICE);
}

}  // namespace r3dm::cli
