// File text quoted in an error message: printable ASCII only, bounded, so that a message about a
// binary or hostile file is safe for a terminal, a log or a JSON record.
#pragma once

#include <string>

namespace restock {

/// `text` with every byte outside printable ASCII written as \xNN, cut after `max_chars`
/// characters of the input ("..." marks the cut).
std::string Printable(const std::string& text, size_t max_chars = 32);

}  // namespace restock
