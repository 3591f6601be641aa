// Phone maps: tables from another phone inventory (espeak-ng mnemonics, Festival radio,
// TIMIT, IPA) into the model's phone set. The tables live in models/phonemaps/*.tsv and are
// compiled into lipcart_core as text (core/CMakeLists.txt), so no tool looks for them at run
// time; a custom table can be read from any path.
//
// Table lines (tab-separated; `#` starts a comment line):
//   symbol <TAB> phone [phone ...] [<TAB> merges-into-next: symbol [symbol ...]]
// Directives: `#! fold-case` (match lower-cased input) and `#! ipa` (strip IPA stress,
// length and diacritics before matching, docs/phone-input.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/status.h"

namespace lipcart {

class PhoneMap {
 public:
  struct Entry {
    std::vector<std::string> phones;        // model phones; a span is split evenly among them
    std::vector<std::string> merge_before;  // when the next symbol is one of these, this
                                            // segment's time joins the next one (closures)
    int line = 0;                           // line in the table
  };

  // Parses a table; `name` is the map's name, `source` the table's file for messages.
  static Result<PhoneMap> Parse(std::string_view text, std::string_view name,
                                std::string_view source);

  // The built-in "espeak", "festival", "timit" or "ipa" table; NotFound for other names.
  static Result<PhoneMap> Builtin(std::string_view name);
  static std::vector<std::string> BuiltinNames();

  // Maps every segment of a phone file (`source`, for messages naming the line). Empty labels
  // stay empty (silence). A symbol missing from the table is an error naming the symbol, the
  // phone file and line, and the table.
  Result<std::vector<LabelSegment>> Apply(const std::vector<LabelSegment>& segments,
                                          std::string_view source) const;

  // The entry for one input symbol after this map's normalisation, or nullptr.
  const Entry* Find(std::string_view symbol) const;
  // The key `symbol` is looked up under (case folding, IPA stripping).
  std::string Normalize(std::string_view symbol) const;

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::unordered_map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::string name_, source_;
  bool fold_case_ = false, ipa_ = false;
  std::unordered_map<std::string, Entry> entries_;
};

// "none" -> nullopt (no mapping); a built-in name; else a path to a .tsv table.
Result<std::optional<PhoneMap>> LoadPhoneMap(std::string_view name_or_path);

}  // namespace lipcart
