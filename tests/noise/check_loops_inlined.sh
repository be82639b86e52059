#!/usr/bin/env bash
# The vector loops of kernel_loops.cpp vectorise only what GCC inlines into them: a lane
# function (kernel_lanes.h) or fast-math helper left out of line turns a loop into one
# scalar call per impulse, 3x slower, with the same bits, so no value test notices.
# This checks the compiled object: every ISA clone present, and no call into
# gabor::lanes or gabor::fastmath. Arguments: the noise library's object files.
set -euo pipefail
obj=""
for o in "$@"; do case "$o" in *kernel_loops.cpp.o) obj=$o ;; esac; done
[ -n "$obj" ] || { echo "kernel_loops.cpp.o not among the objects given" >&2; exit 1; }
dis=$(objdump -drC --no-show-raw-insn "$obj")
for clone in arch_x86_64_v4 arch_x86_64_v3; do
  grep -q "surfaceTermsDispatch.*\[clone \.$clone\]>:" <<<"$dis" ||
    { echo "no $clone clone of surfaceTermsDispatch in $obj" >&2; exit 1; }
done
# Local copies are called without a relocation (call <addr> <name>), others through one.
calls=$(grep -E "(call.*<|R_X86_64_PLT32[[:space:]]+)(void |float |bool )?gabor::(lanes|fastmath)::" <<<"$dis" |
        perl -ne 'print "$1\n" if /(gabor::(?:lanes|fastmath)::\w+(?:<[^>]*>)?)/' | sort | uniq -c || true)
if [ -n "$calls" ]; then
  echo "out-of-line lane calls in $obj (mark them GT_LANE / GT_FASTMATH_INLINE):" >&2
  echo "$calls" >&2
  exit 1
fi
echo "kernel_loops.cpp.o: all lane functions inlined into every clone"
