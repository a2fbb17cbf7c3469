#include "diagrams/rejected_sample_ticks.h"

namespace idlearn {

RejectedSampleTicks::RejectedSampleTicks(const OffsetAdapter* offset, const GaussianProcessErrorModel* gp)
    : offset_(offset), gp_(gp) {}

void RejectedSampleTicks::Update(const Context& context) {
  bool refused = false;
  if (offset_) {
    const std::int64_t count = offset_->RejectedSamples(context);
    refused = refused || count > offset_seen_;
    offset_seen_ = count;
  }
  if (gp_) {
    const std::int64_t count = gp_->RejectedSamples(context);
    refused = refused || count > gp_seen_;
    gp_seen_ = count;
  }
  if (refused) ++ticks_;
}

}  // namespace idlearn
