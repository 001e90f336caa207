#include "core/util/cli_args.h"

#include <cmath>

#include "core/util/numbers.h"

namespace hvc {

StatusOr<double> parse_number_arg(std::string_view flag, std::string_view text) {
  const auto v = parse_real(text);
  if (!v || !std::isfinite(*v)) {
    return invalid_argument(std::string(flag) + ": expected a finite number, got '" +
                            std::string(text) + "'");
  }
  return *v;
}

StatusOr<long long> parse_integer_arg(std::string_view flag, std::string_view text, long long lo,
                                      long long hi) {
  const auto v = parse_integer(text);
  if (!v || *v < lo || *v > hi) {
    return invalid_argument(std::string(flag) + ": expected a whole number in " +
                            std::to_string(lo) + ".." + std::to_string(hi) + ", got '" +
                            std::string(text) + "'");
  }
  return *v;
}

StatusOr<std::array<double, 3>> parse_vec3_arg(std::string_view flag, std::string_view text) {
  std::array<double, 3> out{};
  std::size_t start = 0;
  for (int a = 0; a < 3; ++a) {
    const std::size_t comma = text.find(',', start);
    const bool last = a == 2;
    if (last != (comma == std::string_view::npos)) {
      return invalid_argument(std::string(flag) + ": expected x,y,z, got '" + std::string(text) +
                              "'");
    }
    const std::string_view part = text.substr(start, last ? std::string_view::npos : comma - start);
    HVC_ASSIGN_OR_RETURN(out[static_cast<std::size_t>(a)], parse_number_arg(flag, part));
    start = comma + 1;
  }
  return out;
}

StatusOr<int> parse_choice_arg(std::string_view flag, std::string_view text,
                               std::initializer_list<std::string_view> choices) {
  std::string listed;
  int place = 0;
  for (std::string_view c : choices) {
    if (c == text) return place;
    ++place;
    listed += (place == 1 ? "" : (place == static_cast<int>(choices.size()) ? " or " : ", "));
    listed += c;
  }
  return invalid_argument(std::string(flag) + " must be " + listed + ", not '" + std::string(text) +
                          "'");
}

StatusOr<ImageSize> parse_size_arg(std::string_view flag, std::string_view text) {
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos) {
    return invalid_argument(std::string(flag) + ": expected WxH, got '" + std::string(text) + "'");
  }
  ImageSize s;
  HVC_ASSIGN_OR_RETURN(const long long w, parse_integer_arg(flag, text.substr(0, x), 1, 8192));
  HVC_ASSIGN_OR_RETURN(const long long h, parse_integer_arg(flag, text.substr(x + 1), 1, 8192));
  s.width = static_cast<int>(w);
  s.height = static_cast<int>(h);
  return s;
}

StatusOr<std::string_view> ArgCursor::value() {
  if (i_ + 1 >= argc_) {
    return invalid_argument(std::string(argv_[i_]) + " needs a value");
  }
  const std::string_view v = argv_[i_ + 1];
  i_ += 2;
  return v;
}

}  // namespace hvc
