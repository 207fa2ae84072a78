// SPDX-License-Identifier: MIT
#include "tests/fuzz/fuzz_mutator.h"

#include <cctype>
#include <fstream>
#include <stdexcept>

namespace ecvgrasp::fuzz {
namespace {

// Replacements for a decimal number: beyond every range, at the limits of int and double,
// not finite, negative zero, denormal.
const char* const kExtremeNumbers[] = {"-9223372036854775808",
                                       "9223372036854775807",
                                       "18446744073709551616",
                                       "2147483648",
                                       "-2147483649",
                                       "4294967295",
                                       "65536",
                                       "1e308",
                                       "-1e308",
                                       "1e999",
                                       "-1e-320",
                                       "1e-300",
                                       "0",
                                       "-0",
                                       "-1",
                                       "0.5",
                                       "NaN",
                                       "Infinity",
                                       "1e+20",
                                       "100000",
                                       "3.4e38",
                                       "16385"};

const uint32_t kExtremeWords[] = {0,           1,       0x7fffffffu, 0x80000000u,
                                  0xffffffffu, 0xffffu, 0x10000u,    0x7f800000u /* +inf */,
                                  0x7fc00000u /* NaN */};

bool NumberChar(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' ||
         c == 'e' || c == 'E';
}

}  // namespace

std::vector<std::string> ReadDictionary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<std::string> tokens;
  std::string line;
  while (std::getline(in, line)) {
    const size_t open = line.find('"');
    const size_t close = line.rfind('"');
    if (line.empty() || line[0] == '#' || open == std::string::npos || close <= open) continue;
    std::string token;
    for (size_t i = open + 1; i < close; ++i) {
      if (line[i] != '\\' || i + 1 >= close) {
        token += line[i];
      } else if (line[i + 1] == 'x' && i + 3 < close) {
        token += static_cast<char>(std::stoi(line.substr(i + 2, 2), nullptr, 16));
        i += 3;
      } else {
        token += line[++i];
      }
    }
    tokens.push_back(token);
  }
  return tokens;
}

Mutator::Mutator(uint32_t seed, std::vector<std::string> dictionary)
    : rng_(seed), dictionary_(std::move(dictionary)) {}

size_t Mutator::Below(size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_);
}

std::string Mutator::Mutate(const std::string& input) {
  std::string s = input;
  const size_t count = 1 + Below(4);
  for (size_t i = 0; i < count; ++i) MutateOnce(s);
  return s;
}

void Mutator::MutateOnce(std::string& s) {
  switch (Below(9)) {
    case 0:  // flip a bit
      if (!s.empty()) s[Below(s.size())] ^= static_cast<char>(1 << Below(8));
      break;
    case 1: {  // overwrite a byte with an interesting or random value
      const char values[] = {'\0', '\xff', '\x7f', '\x80', '"', '[', '{', ',', ':', '\n'};
      if (!s.empty()) {
        s[Below(s.size())] =
            Below(2) ? values[Below(sizeof values)] : static_cast<char>(Below(256));
      }
      break;
    }
    case 2:  // truncate
      s.resize(Below(s.size() + 1));
      break;
    case 3: {  // delete a span
      const size_t at = Below(s.size() + 1);
      s.erase(at, 1 + Below(std::min<size_t>(64, s.size() - at + 1)));
      break;
    }
    case 4: {  // duplicate a span
      const size_t at = Below(s.size() + 1);
      const std::string span = s.substr(at, 1 + Below(64));
      s.insert(Below(s.size() + 1), span);
      break;
    }
    case 5:
    case 6:  // insert a dictionary token
      if (!dictionary_.empty())
        s.insert(Below(s.size() + 1), dictionary_[Below(dictionary_.size())]);
      break;
    case 7: {  // replace a decimal number by an extreme value
      const size_t start = Below(s.size() + 1);
      size_t at = start;
      while (at < s.size() && !std::isdigit(static_cast<unsigned char>(s[at]))) ++at;
      if (at == s.size()) break;
      size_t begin = at, end = at;
      while (begin > 0 && NumberChar(s[begin - 1])) --begin;
      while (end < s.size() && NumberChar(s[end])) ++end;
      s.replace(begin, end - begin, kExtremeNumbers[Below(std::size(kExtremeNumbers))]);
      break;
    }
    default: {  // overwrite 4 bytes with an extreme little- or big-endian word
      if (s.size() < 4) break;
      const size_t at = Below(s.size() - 3);
      const uint32_t w = kExtremeWords[Below(std::size(kExtremeWords))];
      const bool big = Below(2);
      for (int k = 0; k < 4; ++k) s[at + k] = static_cast<char>(w >> (8 * (big ? 3 - k : k)));
      break;
    }
  }
}

}  // namespace ecvgrasp::fuzz
