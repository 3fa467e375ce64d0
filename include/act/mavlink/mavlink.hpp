// act/mavlink/mavlink.hpp: the whole MAVLink v2 codec (act::mavlink, C++17 standard library
// only): message structs, constants, encoder, byte-stream parser, decode and visit.
// docs/mavlink.md says what it does and does not do.
#pragma once

#include "act/mavlink/crc.hpp"
#include "act/mavlink/decode.hpp"
#include "act/mavlink/encoder.hpp"
#include "act/mavlink/enums.hpp"
#include "act/mavlink/fields.hpp"
#include "act/mavlink/frame.hpp"
#include "act/mavlink/messages.hpp"
#include "act/mavlink/modes.hpp"
#include "act/mavlink/parser.hpp"
