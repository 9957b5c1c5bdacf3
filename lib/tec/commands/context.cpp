#include "tec/commands/context.hpp"

#include <iostream>

#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"

namespace tec::commands {

RunContext::RunContext() { restart_clock(); }

void RunContext::restart_clock() { start_ = last_mark_ = std::chrono::steady_clock::now(); }

double RunContext::elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

void RunContext::mark(const std::string& stage) {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - last_mark_).count();
  summary()["timings"][stage + "_s"] = seconds;
  last_mark_ = now;
  marked(stage, seconds);
}

void RunContext::note(const std::string& text) const {
  if (!quiet()) std::cerr << name() << ": note: " << text << "\n";
}

void RunContext::stamp(Cloud& c, bool keep_comments) const {
  if (!keep_comments) c.comments.clear();
  c.history.push_back(history_line());
  c.parameters = provenance();
}

void RunContext::write_h5(io::AtomicOutput& out, const std::function<void(h5::File&)>& fill) const {
  io::write_h5(out, [&](h5::File& f) {
    fill(f);
    io::write_root_attrs(f, {history_line()}, provenance());
  });
}

void RunContext::commit(const std::string& output, io::DerivedH5& derived, io::PlySideOutput* view) {
  derived.commit(history_line(), provenance());
  if (view && *view) view->commit();
  mark("write");
  summary()["output"] = output;
}

void RunContext::commit(const std::string& output, io::AtomicOutput& out, io::PlySideOutput* view) {
  out.commit();
  if (view && *view) view->commit();
  mark("write");
  summary()["output"] = output;
}

}  // namespace tec::commands
