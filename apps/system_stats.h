#pragma once
// What the process used, for --timings and the benchmark.
namespace lw {
// Peak resident memory of this process so far, in MB (VmHWM), or 0 where unknown.
double peak_memory_mb();
}  // namespace lw
