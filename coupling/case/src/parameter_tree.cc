#include "tumbler/coupling/case/parameter_tree.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/case/case_value_text.h"

namespace tumbler::coupling::cases {
namespace {

using detail::str;

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos)
    return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

/// A line up to its `#`, blanks around it removed.
std::string without_comment(const std::string& line) {
  return trim(line.substr(0, line.find('#')));
}

std::vector<std::string> split(const std::string& s, const std::string& separator) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t next = s.find(separator, at);
    out.push_back(trim(s.substr(at, next == std::string::npos ? std::string::npos : next - at)));
    if (next == std::string::npos)
      return out;
    at = next + separator.size();
  }
}

/// The whole of `s` (blanks around it aside) as a finite number.
bool parse_real(const std::string& s, double& v) {
  const std::string t = trim(s);
  if (t.empty())
    return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && errno != ERANGE && std::isfinite(v);
}

bool parse_integer(const std::string& s, long& v) {
  const std::string t = trim(s);
  if (t.empty())
    return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtol(t.c_str(), &end, 10);
  return end == t.c_str() + t.size() && errno != ERANGE;
}

std::string range_text(double lower, double upper) {
  auto bound = [](double b) {
    if (b >= std::numeric_limits<double>::max() || b >= double(std::numeric_limits<int>::max()))
      return std::string("inf");
    if (b <= -std::numeric_limits<double>::max() || b <= double(std::numeric_limits<int>::min()))
      return std::string("-inf");
    return str(b);
  };
  return "[" + bound(lower) + ", " + bound(upper) + "]";
}

}  // namespace

// ---------------------------------------------------------------- patterns

bool Pattern::matches(const std::string& value, std::string* why) const {
  auto refuse = [&](const std::string& what) {
    if (why)
      *why = what;
    return false;
  };
  const std::string v = trim(value);
  switch (kind) {
    case Kind::anything:
      return true;
    case Kind::boolean:
      if (v == "true" || v == "false")
        return true;
      return refuse("'" + v + "' is not true or false");
    case Kind::real: {
      double x = 0;
      if (!parse_real(v, x))
        return refuse("'" + v + "' is not a number");
      if (x < lower || x > upper)
        return refuse(v + " is outside " + range_text(lower, upper));
      return true;
    }
    case Kind::integer: {
      long x = 0;
      if (!parse_integer(v, x))
        return refuse("'" + v + "' is not an integer");
      if (double(x) < lower || double(x) > upper)
        return refuse(v + " is outside " + range_text(lower, upper));
      return true;
    }
    case Kind::selection:
      if (std::find(options.begin(), options.end(), v) != options.end())
        return true;
      return refuse("'" + v + "' is not one of " + description());
    case Kind::list: {
      const std::vector<std::string> items =
          v.empty() ? std::vector<std::string>{} : split(v, separator);
      if (items.size() < min_items || items.size() > max_items)
        return refuse(std::to_string(items.size()) + " items where " + description() +
                      " is allowed");
      for (std::size_t k = 0; k < items.size(); ++k) {
        std::string item_why;
        if (!item->matches(items[k], &item_why))
          return refuse("item " + std::to_string(k + 1) + ": " + item_why);
      }
      return true;
    }
  }
  return refuse("unknown pattern");
}

std::string Pattern::description() const {
  switch (kind) {
    case Kind::anything:
      return "any text";
    case Kind::boolean:
      return "true|false";
    case Kind::real:
      return "a number in " + range_text(lower, upper);
    case Kind::integer:
      return "an integer in " + range_text(lower, upper);
    case Kind::selection: {
      std::string s;
      for (const std::string& o : options)
        s += (s.empty() ? "" : "|") + o;
      return s;
    }
    case Kind::list: {
      std::string count;
      if (min_items == max_items)
        count = std::to_string(min_items);
      else if (max_items >= std::numeric_limits<unsigned>::max())
        count = std::to_string(min_items) + " or more";
      else
        count = std::to_string(min_items) + " to " + std::to_string(max_items);
      return count + " items separated by '" + separator + "', each " + item->description();
    }
  }
  return "";
}

namespace patterns {

Pattern Anything() {
  return Pattern{};
}

Pattern Bool() {
  Pattern p;
  p.kind = Pattern::Kind::boolean;
  return p;
}

Pattern Double(double lower, double upper) {
  Pattern p;
  p.kind = Pattern::Kind::real;
  p.lower = lower;
  p.upper = upper;
  return p;
}

Pattern Integer(long lower, long upper) {
  Pattern p;
  p.kind = Pattern::Kind::integer;
  p.lower = double(lower);
  p.upper = double(upper);
  return p;
}

Pattern Selection(const std::string& options) {
  Pattern p;
  p.kind = Pattern::Kind::selection;
  p.options = split(options, "|");
  return p;
}

Pattern List(const Pattern& item,
             std::size_t min_items,
             std::size_t max_items,
             const std::string& separator) {
  Pattern p;
  p.kind = Pattern::Kind::list;
  p.item = std::make_shared<const Pattern>(item);
  p.min_items = min_items;
  p.max_items = max_items;
  p.separator = separator;
  return p;
}

}  // namespace patterns

// ---------------------------------------------------------------- the tree

struct ParameterTree::Section {
  struct Entry {
    std::string name, value, default_value, documentation;
    Pattern pattern;
  };
  std::string name;
  std::vector<Entry> entries;                      ///< in declaration order
  std::vector<std::unique_ptr<Section>> children;  ///< in declaration order

  Entry* entry(const std::string& n) {
    for (Entry& e : entries)
      if (e.name == n)
        return &e;
    return nullptr;
  }
  const Entry* entry(const std::string& n) const { return const_cast<Section*>(this)->entry(n); }
  Section* child(const std::string& n) {
    for (auto& c : children)
      if (c->name == n)
        return c.get();
    return nullptr;
  }
};

ParameterTree::ParameterTree() : root_(std::make_unique<Section>()) {
  path_.push_back(root_.get());
}
ParameterTree::~ParameterTree() = default;

ParameterTree::Section& ParameterTree::current() {
  return *path_.back();
}
const ParameterTree::Section& ParameterTree::current() const {
  return *path_.back();
}

void ParameterTree::enter_subsection(const std::string& name) {
  Section* c = current().child(name);
  if (!c) {
    current().children.push_back(std::make_unique<Section>());
    c = current().children.back().get();
    c->name = name;
  }
  path_.push_back(c);
}

void ParameterTree::leave_subsection() {
  if (path_.size() < 2)
    throw std::logic_error("ParameterTree: leave_subsection without a subsection open");
  path_.pop_back();
}

void ParameterTree::declare_entry(const std::string& name,
                                  const std::string& default_value,
                                  const Pattern& pattern,
                                  const std::string& documentation) {
  std::string why;
  if (!pattern.matches(default_value, &why))
    throw std::logic_error("ParameterTree: the default of '" + name + "' does not match: " + why);
  if (current().entry(name))
    throw std::logic_error("ParameterTree: '" + name + "' declared twice");
  const std::string v = trim(default_value);
  current().entries.push_back(Section::Entry{name, v, v, documentation, pattern});
}

const std::string& ParameterTree::get(const std::string& name) const {
  const Section::Entry* e = current().entry(name);
  if (!e)
    throw std::logic_error("ParameterTree: no parameter '" + name + "' in subsection '" +
                           current().name + "'");
  return e->value;
}

double ParameterTree::get_double(const std::string& name) const {
  double v = 0;
  if (!parse_real(get(name), v))
    throw std::logic_error("ParameterTree: '" + name + "' is not a number");
  return v;
}

long ParameterTree::get_integer(const std::string& name) const {
  long v = 0;
  if (!parse_integer(get(name), v))
    throw std::logic_error("ParameterTree: '" + name + "' is not an integer");
  return v;
}

bool ParameterTree::get_bool(const std::string& name) const {
  return trim(get(name)) == "true";
}

void ParameterTree::parse(const std::string& text, const std::string& source) {
  std::vector<Section*> open{root_.get()};
  std::vector<int> opened_at;  // the line of each open subsection
  auto where = [&](int line) { return source + ":" + std::to_string(line) + ": "; };
  auto section_path = [&] {
    std::string p;
    for (std::size_t k = 1; k < open.size(); ++k)
      p += (p.empty() ? "" : "/") + open[k]->name;
    return p;
  };
  auto path_of = [&](const std::string& name) {
    const std::string p = section_path();
    return p.empty() ? name : p + "/" + name;
  };
  auto names_of = [](const auto& items, auto name) {
    std::string s;
    for (const auto& it : items)
      s += (s.empty() ? "" : ", ") + name(it);
    return s.empty() ? std::string("none") : s;
  };
  std::istringstream in(text);
  int line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    const int first_line = line_no;
    std::string line = without_comment(raw);
    // A trailing backslash carries the statement on to the next line.
    while (!line.empty() && line.back() == '\\') {
      line.pop_back();
      std::string next;
      if (!std::getline(in, next))
        break;
      ++line_no;
      line += " " + without_comment(next);
    }
    if (line.empty())
      continue;
    if (line.rfind("subsection ", 0) == 0 || line == "subsection") {
      const std::string name = trim(line.substr(10));
      Section* c = open.back()->child(name);
      if (!c)
        throw CaseInputError(
            where(first_line) + "no subsection '" + path_of(name) + "'; allowed here: " +
            names_of(open.back()->children, [](const auto& s) { return s->name; }));
      open.push_back(c);
      opened_at.push_back(first_line);
    } else if (line == "end") {
      if (open.size() < 2)
        throw CaseInputError(where(first_line) + "'end' without a subsection to close");
      open.pop_back();
      opened_at.pop_back();
    } else if (line.rfind("set ", 0) == 0) {
      const auto eq = line.find('=');
      if (eq == std::string::npos)
        throw CaseInputError(where(first_line) + "'" + line +
                             "': a parameter is set as 'set Name = value'");
      const std::string name = trim(line.substr(4, eq - 4));
      const std::string value = trim(line.substr(eq + 1));
      Section::Entry* e = open.back()->entry(name);
      if (!e && open.size() < 2)
        throw CaseInputError(where(first_line) + name +
                             ": no such parameter; every parameter is in a subsection");
      if (!e)
        throw CaseInputError(where(first_line) + path_of(name) + ": no such parameter; those of " +
                             section_path() + " are " +
                             names_of(open.back()->entries, [](const auto& x) { return x.name; }));
      std::string why;
      if (!e->pattern.matches(value, &why))
        throw CaseInputError(where(first_line) + path_of(name) + ": " + why +
                             " (allowed: " + e->pattern.description() + ")");
      e->value = value;
    } else {
      throw CaseInputError(where(first_line) + "'" + line +
                           "' is not 'subsection Name', 'set Name = value' or 'end'");
    }
  }
  if (open.size() > 1)
    throw CaseInputError(where(opened_at.back()) + "subsection '" + open.back()->name +
                         "' is not closed by 'end'");
}

std::string ParameterTree::print() const {
  std::ostringstream out;
  out << "# Every parameter with its meaning, its allowed values and its default.\n";
  // Each subsection's parameters, their names aligned, then its subsections; a blank line
  // between any two of them.
  auto print_section = [&](auto& self, const Section& s, const std::string& indent) -> void {
    std::size_t width = 0;
    for (const auto& e : s.entries)
      width = std::max(width, e.name.size());
    bool first = true;
    auto separate = [&] {
      if (!first)
        out << "\n";
      first = false;
    };
    for (const auto& e : s.entries) {
      separate();
      // The meaning, wrapped at about 80 columns.
      std::istringstream words(e.documentation);
      std::string line, word;
      while (words >> word) {
        if (!line.empty() && indent.size() + 2 + line.size() + 1 + word.size() > 80) {
          out << indent << "# " << line << "\n";
          line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
      }
      if (!line.empty())
        out << indent << "# " << line << "\n";
      out << indent << "# Allowed: " << e.pattern.description() << "\n";
      out << indent << "set " << e.name << std::string(width - e.name.size(), ' ') << " ="
          << (e.default_value.empty() ? "" : " ") << e.default_value << "\n";
    }
    for (const auto& c : s.children) {
      separate();
      out << indent << "subsection " << c->name << "\n";
      self(self, *c, indent + "  ");
      out << indent << "end\n";
    }
  };
  print_section(print_section, *root_, "");
  return out.str();
}

}  // namespace tumbler::coupling::cases
