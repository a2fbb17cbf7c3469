#pragma once
/// @file
/// Counts the control ticks whose measurement a learner refused, each tick once.

#include <cstdint>

#include "blocks/framework/context.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/offset_adapter.h"

namespace idlearn {

/// The offset adapter and the GP each count the non-finite measurements they refuse; a bad sample
/// usually reaches both, so their sum counts it twice. This counter reads both after every tick and
/// counts a tick once if either refused its sample. Either learner may be null (not in the diagram).
class RejectedSampleTicks {
 public:
  RejectedSampleTicks(const OffsetAdapter* offset, const GaussianProcessErrorModel* gp);

  /// Reads the learners' counters in `context`; call it once per tick and once more at the end of the run
  /// (the counters only grow, so calling it again without a tick in between changes nothing).
  void Update(const Context& context);

  /// Ticks at which at least one learner refused its measurement, up to the last Update().
  std::int64_t ticks() const { return ticks_; }

 private:
  const OffsetAdapter* offset_;
  const GaussianProcessErrorModel* gp_;
  std::int64_t offset_seen_ = 0;
  std::int64_t gp_seen_ = 0;
  std::int64_t ticks_ = 0;
};

}  // namespace idlearn
