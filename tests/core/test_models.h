// Small hand-built models for unit tests that must not depend on training.
#pragma once

#include <memory>

#include "lipcart/model.h"
#include "lipcart/synthesizer.h"

namespace lipcart::testing {

// 3 markers, K = 2. Every phone p has its own root-only tree whose target is
// (p, -0.5 p) at relative time 0.5, except "t": its tree asks R-Rounded and answers
// (30, 30) at 0.3 when the right neighbour is rounded, (-30, -30) at 0.7 otherwise.
Model TinyModel();
std::shared_ptr<const Synthesizer> TinySynthesizer();

}  // namespace lipcart::testing
