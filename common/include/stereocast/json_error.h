// The message for JSON text the rig and display readers refuse (internal to those readers).
#pragma once

#include <exception>
#include <string>
#include <string_view>

namespace stereocast::detail {

// `error` is what nlohmann::json::parse threw on `text`. A syntax error keeps the library's
// message ("at line L, column C"); a number beyond a double ("1e999", the only way JSON spells
// an infinity) is placed by line, column and field path ("screen.size_m[1]"), which the
// library's message leaves out.
std::string json_error_message(std::string_view text, const std::exception& error);

}  // namespace stereocast::detail
