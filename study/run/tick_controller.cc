#include "study/run/tick_controller.h"

#include <stdexcept>

namespace mfstudy::study {

std::unique_ptr<TickController> MakeTickController(const ControllerConfig& c,
                                                   int num_dofs) {
  switch (c.variant) {
    case Variant::kRnn:
    case Variant::kRnnNoOpt:  // the same network; c = 0 in its QP
      return MakeRnnTickController(c, num_dofs);
    case Variant::kJmpi:
      return MakeJmpiTickController(c);
  }
  throw std::invalid_argument("unknown controller variant");
}

}  // namespace mfstudy::study
