// Picks the reader for a file. Magic bytes win over the extension (a .obj
// that starts with "ply" is read as PLY); OBJ has no magic, so it is chosen
// by its extension alone.
#include "pwmesh/scene_reader.h"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "pwmesh/file_io.h"

namespace pwmesh {
namespace {

constexpr size_t kSniffBytes = 512;

enum class Kind { Unknown, Obj, Ply, Off, Gltf };

std::string lowerExtension(const std::string& path) {
  size_t slash = path.find_last_of("/\\");
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// The first word after blank lines and '#' comment lines.
std::string_view firstWord(std::string_view s) {
  size_t i = 0;
  for (;;) {
    while (i < s.size() && isSpace(s[i])) ++i;
    if (i < s.size() && s[i] == '#') {
      size_t nl = s.find('\n', i);
      if (nl == std::string_view::npos) return {};
      i = nl + 1;
      continue;
    }
    break;
  }
  size_t end = i;
  while (end < s.size() && !isSpace(s[end]) && s[end] != '#') ++end;
  return s.substr(i, end - i);
}

// The OFF family: [ST][C][N][4][n]OFF.
bool looksLikeOff(std::string_view word) {
  if (word.size() < 3 || word.size() > 9 || word.substr(word.size() - 3) != "OFF") return false;
  for (char c : word.substr(0, word.size() - 3))
    if (std::string_view("STCN4n").find(c) == std::string_view::npos) return false;
  return true;
}

Kind kindFromMagic(std::string_view head) {
  if (head.substr(0, 4) == "glTF") return Kind::Gltf;
  if (head.size() >= 4 && head.substr(0, 3) == "ply" && (head[3] == '\n' || head[3] == '\r')) return Kind::Ply;
  if (looksLikeOff(firstWord(head))) return Kind::Off;
  return Kind::Unknown;
}

Kind kindFromExtension(const std::string& ext) {
  if (ext == "obj") return Kind::Obj;
  if (ext == "ply") return Kind::Ply;
  if (ext == "off") return Kind::Off;
  if (ext == "gltf" || ext == "glb") return Kind::Gltf;
  return Kind::Unknown;
}

}  // namespace

Result<Scene> readScene(const std::string& path) {
  Result<std::string> head = loadFilePrefix(path, kSniffBytes);
  if (!head) return head.status();
  if (head->empty()) return errorStatus(StatusCode::ParseError, path + ": the file is empty");
  Kind kind = kindFromMagic(*head);
  if (kind == Kind::Unknown) kind = kindFromExtension(lowerExtension(path));
  switch (kind) {
    case Kind::Obj: return readObj(path);
    case Kind::Ply: return readPly(path);
    case Kind::Off: return readOff(path);
    case Kind::Gltf: return readGltf(path);
    case Kind::Unknown: break;
  }
  return errorStatus(StatusCode::Unsupported,
                     path + ": unknown file type (pwmesh reads .obj, .ply, .off, .gltf and .glb files)");
}

}  // namespace pwmesh
