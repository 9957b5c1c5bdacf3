#pragma once
// Third-party readers that are not hardened against hostile files — libhdf5 1.10, PCL 1.13's
// PCD reader, assimp 5.2 — crash, hang or allocate without bound on damaged input (fuzz/
// RESULTS.md). tec runs them once in a forked child first: if the child dies, the file is
// refused with one line (exit 65) and the tool never meets the fault. TEC_CONTAIN=0 skips it.
#include <functional>
#include <string>

namespace tec::io {

struct ContainLimits {
  unsigned seconds = 60;                   // wall time of the child
  unsigned long long memory = 4ull << 30;  // address space the child may add (not under ASan)
};

enum class ChildEnd { ok, crashed, timed_out, interrupted, failed, skipped };
struct ChildResult {
  ChildEnd end = ChildEnd::skipped;
  int code = 0;  // exit status (ok, failed) or signal (crashed, interrupted)
};

// False when TEC_CONTAIN=0.
bool containment_enabled();

// Runs `body` in a forked child (stdio on /dev/null, default signal dispositions, no core file,
// the memory allowance, an alarm); its return value is the child's exit status, 0 for normal.
// `skipped` when containment is off or no process can be made (the caller then reads as
// without it).
ChildResult run_in_child(const std::function<int()>& body, const ContainLimits& limits = {});

// Fails naming `name` unless the child ended normally: Exit::data with
// "<who> crashed <doing> (Segmentation fault)", "<who> did not finish <doing> in 60 s", or
// "<who> failed <doing> (status 1)" (a sanitizer's report); Exit::internal when interrupted.
void refuse_unless_normal(const ChildResult& r, const std::string& name, const std::string& who, const std::string& doing,
                          const ContainLimits& limits = {});

// run_in_child + refuse_unless_normal for an attempt of the real read: a tec::Error thrown in
// the child counts as normal (the parent meets the same error when it reads), std::bad_alloc
// within the allowance as "needed more than N MiB <doing>".
void contain(const std::string& name, const std::string& who, const std::string& doing, const std::function<void()>& attempt,
             const ContainLimits& limits = {});

}  // namespace tec::io
