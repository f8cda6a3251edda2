#pragma once
// Values quoted inside error messages: one line, bounded length, no raw control bytes, so a
// 10 MB token or a binary header never floods a terminal.
#include <cstddef>
#include <string>
#include <string_view>

namespace sot {

/// `"value"` for an error message: control bytes, DEL, backslash and quote escaped (\n, \t, \xNN,
/// \\, \"), bytes that are not well-formed UTF-8 escaped as \xNN (well-formed UTF-8 is kept), cut
/// after max_bytes input bytes (never inside a UTF-8 sequence) with `..." (N bytes)` appended
/// when longer. The one quoting of user values in the project's messages.
std::string quote_for_error(std::string_view value, std::size_t max_bytes = 80);

}  // namespace sot
