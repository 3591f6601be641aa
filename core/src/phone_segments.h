// Helpers shared by the phone readers in phone_input.h. Internal to lipcart_core.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/status.h"

namespace lipcart::phone_input {

// Checks that `seg` follows `prev` with neither gap nor overlap, in the HTK reader's words.
Status CheckContiguous(const LabelSegment& prev, const LabelSegment& seg, std::string_view source);

// "12.5 ms" / "0.25 s" for messages.
std::string Ms(double ms);
std::string Seconds(double s);

// Parses a plain decimal number (no sign other than '-', no hex, finite); false otherwise.
bool ParseDecimal(std::string_view token, double* out);

// `ticks` as a decimal with trailing zeros removed: ticks / divisor with `decimals` places.
std::string FormatFixed(Ticks ticks, Ticks divisor, int decimals);

}  // namespace lipcart::phone_input
