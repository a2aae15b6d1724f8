#pragma once
/// @file
/// The configuration hash of campaign runs and shards: FNV-1a (64 bit) of a text, as 16 hex
/// digits. Not cryptographic: it tells configurations apart, it does not authenticate them.

#include <string>

namespace wayguide::config {

/// FNV-1a of `text`, 16 lower-case hex digits.
std::string fnv1a_hex(const std::string& text);

}  // namespace wayguide::config
