// Which instruction-set version runs.
#include "util/instruction_set.hpp"

#include <cstdlib>
#include <cstring>
#include <optional>

namespace surge {

bool instructionSetAvailable(InstructionSet set) {
  if (set == InstructionSet::baseline) return true;
#if SURGE_INSTRUCTION_SET_VERSIONS
  __builtin_cpu_init();
  const bool avx2Fma = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return set == InstructionSet::avx512 ? avx2Fma && __builtin_cpu_supports("avx512f") : avx2Fma;
#else
  return false;
#endif
}

bool fusesMultiplyAdds(InstructionSet set) { return set != InstructionSet::baseline || kBaselineFused; }

InstructionSet widestAvailableUpTo(InstructionSet set) {
  if (set == InstructionSet::avx512 && !instructionSetAvailable(set)) set = InstructionSet::avx2Fma;
  return instructionSetAvailable(set) ? set : InstructionSet::baseline;
}

InstructionSet widestInstructionSet() {
  static const InstructionSet widest = widestAvailableUpTo(InstructionSet::avx512);
  return widest;
}

const char* instructionSetName(InstructionSet set) {
  switch (set) {
    case InstructionSet::avx2Fma: return "avx2";
    case InstructionSet::avx512: return "avx512";
    case InstructionSet::baseline: break;
  }
  return "baseline";
}

namespace {

constexpr InstructionSet kInstructionSets[] = {InstructionSet::baseline, InstructionSet::avx2Fma, InstructionSet::avx512};

// SURGE_MOC_KERNEL, when set and not empty.
const char* requestedInstructionSet() {
  const char* requested = std::getenv("SURGE_MOC_KERNEL");
  return requested != nullptr && *requested != '\0' ? requested : nullptr;
}

// The available set SURGE_MOC_KERNEL names, or none.
std::optional<InstructionSet> requestedAvailableInstructionSet() {
  const char* requested = requestedInstructionSet();
  if (requested == nullptr) return std::nullopt;
  for (const InstructionSet set : kInstructionSets) {
    if (instructionSetAvailable(set) && std::strcmp(requested, instructionSetName(set)) == 0) return set;
  }
  return std::nullopt;
}

}  // namespace

std::string instructionSetRequestProblem() {
  const char* requested = requestedInstructionSet();
  if (requested == nullptr || requestedAvailableInstructionSet()) return {};
  std::string available;
  for (const InstructionSet set : kInstructionSets) {
    if (!instructionSetAvailable(set)) continue;
    if (!available.empty()) available += ", ";
    available += instructionSetName(set);
  }
  return "SURGE_MOC_KERNEL=" + std::string(requested) + ": no such MOC kernel version on this build and processor (expected one of: " +
         available + ")";
}

InstructionSet selectedInstructionSet() {
  static const InstructionSet selected = requestedAvailableInstructionSet().value_or(widestInstructionSet());
  return selected;
}

}  // namespace surge
