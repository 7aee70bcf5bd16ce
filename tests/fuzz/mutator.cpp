#include "mutator.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace fuzz {

std::uint64_t Rng::next() {
  std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

namespace {

// Values a hostile or careless user writes where a number belongs.
const char* const kHostileValues[] = {
    "1e308", "-1e308", "1e309", "-1e999", "4.9e-324", "1e-320", "-0", "-0.0", "0", "1", "-1", "2.5", "nan", "-nan",
    "inf", "-inf", "+inf", "NaN", "Infinity", "0x10", "0x1p3", "0X1P-3", "0b101", "0o17", "1_000", "99999999999999999999999",
    "9223372036854775807", "9223372036854775808", "-9223372036854775809", "18446744073709551616", "", " ", "1e", "e5",
    ".", ".5", "5.", "+1", "--1", "1.2.3", "1,5", "1e+", "true", "\"x\"", "\"\"", "[1, 2]", "[]", "{a = 1}", "{}",
    "1979-05-27", "07:32:00", "1979-05-27T07:32:00Z", "\xc2\xb5", "\xd9\xa3", "\xef\xbc\x91", "\u200B1",
    "\xef\xbb\xbf", "\xc3\x28", "\xff\xfe", "\"\xf0\x9f\x98\x80\""};

const char kInterestingBytes[] = {'\0', '\n', '\r', '\t', ' ', '=', '[', ']', '"', '\'', ',', '#', '.', '-', '+',
                                  'e', 'x', '0', '9', '{', '}', '\\', static_cast<char>(0xff), static_cast<char>(0xc3)};

std::string hostile_value(Rng& rng) {
  constexpr std::size_t n = sizeof kHostileValues / sizeof kHostileValues[0];
  std::string v = kHostileValues[rng.below(n)];
  if (v == "1") {  // long digit runs
    const std::size_t length = 1 + rng.below(400);
    v = std::string(length, static_cast<char>('0' + rng.below(10)));
  }
  return v;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

bool number_char(char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+'; }

// [begin, end) of every run of number characters that holds a digit.
std::vector<std::pair<std::size_t, std::size_t>> numbers_in(const std::string& s) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < s.size();) {
    if (!number_char(s[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    bool digit = false;
    for (; j < s.size() && number_char(s[j]); ++j) digit = digit || std::isdigit(static_cast<unsigned char>(s[j]));
    if (digit) out.emplace_back(i, j);
    i = j;
  }
  return out;
}

// The value of a "key = value" line or one field of a CSV line, replaced.
std::string replace_value(const std::string& s, Rng& rng) {
  auto lines = lines_of(s);
  if (lines.empty()) return s;
  std::string& l = lines[rng.below(lines.size())];
  if (const auto eq = l.find('='); eq != std::string::npos) {
    l = l.substr(0, eq + 1) + " " + hostile_value(rng);
  } else {
    std::vector<std::size_t> commas{0};
    for (std::size_t i = 0; i < l.size(); ++i)
      if (l[i] == ',') commas.push_back(i + 1);
    const std::size_t k = rng.below(commas.size()), from = commas[k];
    const std::size_t to = std::min(l.find(',', from), l.size());
    l = l.substr(0, from) + hostile_value(rng) + l.substr(to);
  }
  return join(lines);
}

std::string mutate_once(std::string s, const std::vector<std::string>& others, Rng& rng) {
  auto lines = lines_of(s);
  switch (rng.below(12)) {
    case 0:  // bit flip
      if (!s.empty()) {
        const std::size_t at = rng.below(s.size()), bit = rng.below(8);
        s[at] ^= static_cast<char>(1u << bit);
      }
      return s;
    case 1: {  // byte insert
      const char c = rng.below(2) ? kInterestingBytes[rng.below(sizeof kInterestingBytes)] : static_cast<char>(rng.below(256));
      s.insert(s.begin() + static_cast<std::ptrdiff_t>(rng.below(s.size() + 1)), c);
      return s;
    }
    case 2:  // bytes deleted
      if (!s.empty()) {
        const std::size_t at = rng.below(s.size());
        s.erase(at, 1 + rng.below(8));
      }
      return s;
    case 3:  // line duplicated (repeated keys, repeated rows)
      if (!lines.empty()) {
        const std::size_t k = rng.below(lines.size());
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size() + 1)), lines[k]);
      }
      return join(lines);
    case 4:  // two lines swapped (a key in another table, rows out of order, header moved)
      if (lines.size() >= 2) {
        const std::size_t a = rng.below(lines.size()), b = rng.below(lines.size());
        std::swap(lines[a], lines[b]);
      }
      return join(lines);
    case 5:  // a line dropped
      if (!lines.empty()) lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size())));
      return join(lines);
    case 6:
    case 7: {  // a number replaced by an extreme
      const auto nums = numbers_in(s);
      if (nums.empty()) return replace_value(s, rng);
      const auto [b, e] = nums[rng.below(nums.size())];
      return s.substr(0, b) + hostile_value(rng) + s.substr(e);
    }
    case 8:  // a value replaced (emptied, unicode, another type)
      return replace_value(s, rng);
    case 9:  // truncated
      return s.substr(0, rng.below(s.size() + 1));
    case 10:  // a line of another input spliced in
      if (!others.empty()) {
        const auto donor = lines_of(others[rng.below(others.size())]);
        if (!donor.empty()) {
          const std::size_t at = rng.below(lines.size() + 1), k = rng.below(donor.size());
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), donor[k]);
        }
      }
      return join(lines);
    default:  // a line repeated many times, or a very long line
      if (!lines.empty()) {
        const std::string l = lines[rng.below(lines.size())];
        if (rng.below(2)) {
          lines.insert(lines.end(), 50 + rng.below(500), l);
        } else {
          const std::size_t k = rng.below(lines.size()), n = 10000 + rng.below(100000);
          lines[k] = std::string(n, l.empty() ? '1' : l[0]);
        }
      }
      return join(lines);
  }
}

}  // namespace

std::string mutate(const std::string& seed, const std::vector<std::string>& others, Rng& rng) {
  std::string s = seed;
  for (std::size_t k = 1 + rng.below(4); k-- > 0;) s = mutate_once(std::move(s), others, rng);
  return s;
}

std::string mutate_assignment(const std::string& seed, Rng& rng) {
  // The keys of the seed, as section.key.
  std::vector<std::string> keys;
  std::string section;
  for (const auto& l : lines_of(seed)) {
    if (!l.empty() && l[0] == '[') section = l.substr(1, l.find(']') - 1);
    else if (const auto eq = l.find(" = "); eq != std::string::npos && !l.empty() && l[0] != '#')
      keys.push_back(section + "." + l.substr(0, eq));
  }
  std::string key = keys.empty() ? "run.seed" : keys[rng.below(keys.size())];
  switch (rng.below(6)) {
    case 0: key = key.substr(0, key.find('.')); break;             // a section as a key
    case 1: key += ".extra"; break;                                  // a value as a section
    case 2: key.insert(rng.below(key.size() + 1), 1, '.'); break;    // an empty part
    case 3: {
      const std::size_t at = rng.below(key.size()), bit = rng.below(7);
      key[at] ^= static_cast<char>(1u << bit);
      break;
    }
    default: break;                                                  // the key as it is
  }
  const bool with_equals = rng.below(8) != 0;  // (one call per statement: argument order is unspecified)
  return key + (with_equals ? "=" : "") + hostile_value(rng);
}

}  // namespace fuzz
