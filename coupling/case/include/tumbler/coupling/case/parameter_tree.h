#pragma once
/// @file parameter_tree.h
/// The case file's grammar and its declared parameters: subsections, `set Name = value` lines
/// and `#` comments, every value checked against the pattern it was declared with. Plain C++, so
/// that a case reads the same wherever Tumbler is built (with or without deal.II).
///
///   subsection Mill
///     set Diameter = 1.41   # [m]
///   end
///
/// A value may go on over several lines, each but the last ending in a backslash; a subsection
/// may be opened more than once (its entries are one set). Setting a parameter twice keeps the
/// last value.

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace tumbler::coupling::cases {

/// What a parameter's value may be.
class Pattern {
 public:
  enum class Kind { anything, boolean, real, integer, selection, list };

  /// Whether `value` matches; if not, `why` (when given) says what is wrong with it.
  bool matches(const std::string& value, std::string* why = nullptr) const;
  /// The allowed values, for the reference and the messages ("a number in [0, 1]").
  std::string description() const;

  Kind kind = Kind::anything;
  double lower = 0, upper = 0;               ///< real, integer: the closed range
  std::vector<std::string> options;          ///< selection
  std::shared_ptr<const Pattern> item;       ///< list: each item's pattern
  std::size_t min_items = 0, max_items = 0;  ///< list
  std::string separator = ",";               ///< list
};

namespace patterns {
Pattern Anything();
/// true or false.
Pattern Bool();
/// A finite number in [lower, upper].
Pattern Double(double lower = -std::numeric_limits<double>::max(),
               double upper = std::numeric_limits<double>::max());
/// An integer in [lower, upper].
Pattern Integer(long lower = std::numeric_limits<int>::min(),
                long upper = std::numeric_limits<int>::max());
/// One of the options, given as "a|b|c".
Pattern Selection(const std::string& options);
/// Between min_items and max_items items, separated by `separator`, each matching `item`
/// (surrounding blanks are not part of an item).
Pattern List(const Pattern& item,
             std::size_t min_items = 0,
             std::size_t max_items = std::numeric_limits<unsigned>::max(),
             const std::string& separator = ",");
}  // namespace patterns

/// The declared parameters of a case and the values a case text gave them. Declaration and
/// reading go through the current subsection, as the case file nests them.
class ParameterTree {
 public:
  ParameterTree();
  ~ParameterTree();
  ParameterTree(const ParameterTree&) = delete;
  ParameterTree& operator=(const ParameterTree&) = delete;

  void enter_subsection(const std::string& name);  ///< created if new
  void leave_subsection();

  /// Declares a parameter of the current subsection; its default must match its pattern (a
  /// std::logic_error otherwise: a fault of the program, not of a case).
  void declare_entry(const std::string& name,
                     const std::string& default_value,
                     const Pattern& pattern,
                     const std::string& documentation = "");

  /// Reads a case text. A line that is not a subsection, `set`, `end`, comment or blank, an
  /// unknown subsection or parameter, a value its pattern refuses, or an unclosed subsection
  /// throws CaseInputError naming `source`, the line, the parameter and what is allowed.
  void parse(const std::string& text, const std::string& source);

  /// The value of a parameter of the current subsection (its default unless the case set it).
  const std::string& get(const std::string& name) const;
  double get_double(const std::string& name) const;
  long get_integer(const std::string& name) const;
  bool get_bool(const std::string& name) const;

  /// Every parameter in declaration order, with its meaning, allowed values and default, in
  /// case-file syntax.
  std::string print() const;

 private:
  struct Section;
  const Section& current() const;
  Section& current();
  std::unique_ptr<Section> root_;
  std::vector<Section*> path_;  ///< the open subsections, root first
};

}  // namespace tumbler::coupling::cases
