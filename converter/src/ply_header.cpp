#include "ply_header.h"

#include <optional>

#include "text_cursor.h"

namespace pwmesh {
namespace {

std::optional<PlyType> typeFromName(std::string_view name) {
  struct Entry {
    const char* name;
    PlyType type;
  };
  // The original PLY names and the sized ones later writers use.
  static const Entry kTypes[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64},
  };
  for (const Entry& e : kTypes)
    if (name == e.name) return e.type;
  return std::nullopt;
}

}  // namespace

int plyTypeSize(PlyType type) {
  switch (type) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool plyTypeIsInteger(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

const char* plyTypeName(PlyType type) {
  switch (type) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "?";
}

int PlyElement::findProperty(std::string_view wanted) const {
  for (size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == wanted) return int(i);
  return -1;
}

uint64_t PlyElement::minimumEntryBytes(PlyFormat format) const {
  uint64_t bytes = 0;
  for (const PlyProperty& p : properties) {
    if (format == PlyFormat::Ascii) bytes += 2;
    else bytes += uint64_t(plyTypeSize(p.isList ? p.countType : p.type));
  }
  return bytes;
}

Result<PlyHeader> parsePlyHeader(std::string_view file) {
  TextCursor cur(file);
  auto error = [&](const std::string& message) {
    return errorStatus(StatusCode::ParseError, "header line " + std::to_string(cur.line()) + ": " + message);
  };
  cur.skipBlanks();
  if (cur.word() != "ply") return errorStatus(StatusCode::ParseError, "not a PLY file: it does not start with 'ply'");
  cur.skipBlanks();
  if (!cur.atLineEnd()) return errorStatus(StatusCode::ParseError, "not a PLY file: the first line is not just 'ply'");
  cur.nextLine();

  PlyHeader header;
  bool haveFormat = false;
  for (;;) {
    if (cur.atEnd()) return error("the header has no end_header line");
    cur.skipBlanks();
    std::string_view kw = cur.word();
    auto next = [&] {
      cur.skipBlanks();
      return cur.word();
    };
    if (kw.empty() || kw == "comment" || kw == "obj_info") {
      // Blank lines, comments and obj_info carry nothing pwmesh reads.
    } else if (kw == "format") {
      std::string_view fmt = next(), version = next();
      if (fmt == "ascii") header.format = PlyFormat::Ascii;
      else if (fmt == "binary_little_endian") header.format = PlyFormat::BinaryLittleEndian;
      else if (fmt == "binary_big_endian") header.format = PlyFormat::BinaryBigEndian;
      else return error("unknown format " + quoteWord(fmt));
      if (version != "1.0") return errorStatus(StatusCode::Unsupported, "PLY version " + quoteWord(version) + " is not supported (only 1.0)");
      haveFormat = true;
    } else if (kw == "element") {
      PlyElement e;
      e.name = std::string(next());
      std::string_view countWord = next();
      int64_t count = 0;
      if (e.name.empty() || !parseInt(countWord, count) || count < 0)
        return error("expected 'element <name> <count>', found count " + quoteWord(countWord));
      e.count = uint64_t(count);
      header.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (header.elements.empty()) return error("a property comes before any element");
      PlyProperty p;
      std::string_view typeWord = next();
      if (typeWord == "list") {
        p.isList = true;
        std::string_view countWord = next();
        auto countType = typeFromName(countWord);
        if (!countType) return error("unknown list count type " + quoteWord(countWord));
        if (!plyTypeIsInteger(*countType)) return error("a list count type must be an integer type, not " + quoteWord(countWord));
        p.countType = *countType;
        typeWord = next();
      }
      auto type = typeFromName(typeWord);
      if (!type) return error("unknown property type " + quoteWord(typeWord));
      p.type = *type;
      p.name = std::string(next());
      if (p.name.empty()) return error("a property has no name");
      header.elements.back().properties.push_back(std::move(p));
    } else if (kw == "end_header") {
      cur.nextLine();
      break;
    } else {
      return error("unexpected " + quoteWord(kw));
    }
    cur.nextLine();
  }
  if (!haveFormat) return errorStatus(StatusCode::ParseError, "the header has no format line");
  header.dataOffset = cur.offset();
  header.dataLine = cur.line();
  return header;
}

}  // namespace pwmesh
