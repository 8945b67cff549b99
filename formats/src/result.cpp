#include "graspd/formats/result.hpp"

namespace graspd::formats {

const ArmPlanInfo* arm_plan_of(const Result& r, uint32_t grasp) {
  if (!r.arm) return nullptr;
  for (const auto& p : r.arm->plans) {
    if (p.grasp == grasp) return &p;
  }
  return nullptr;
}

}  // namespace graspd::formats
