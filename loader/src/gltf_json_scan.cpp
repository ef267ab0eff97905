#include "gltf_json_scan.h"

#include <algorithm>
#include <iterator>
#include <utility>

#include <nlohmann/json.hpp>

#include "extension_json.h"
#include "pwmesh/codec/format.h"

namespace pwmesh::detail {
namespace {

using json = nlohmann::json;  // only for its SAX parser and number types

Status parseError(const std::string& where, const std::string& what) { return Status(StatusCode::ParseError, where + ": " + what); }

// What of a value to keep. The default keeps a number, string or literal, and
// an array or object only as an empty one.
struct KeepRule {
  std::vector<std::pair<std::string, const KeepRule*>> members;  // kept object members, each with its rule
  bool anyMember = false;            // every member kept (as by the default rule), up to maxEntries
  const KeepRule* element = nullptr;  // the rule of an array's elements; none kept without one
  size_t maxEntries = SIZE_MAX;       // members or elements past this many are not kept
  const KeepRule* memberRule(const std::string& key) const;
};

const KeepRule kValue{};

const KeepRule* KeepRule::memberRule(const std::string& key) const {
  if (anyMember) return &kValue;
  for (const auto& [name, rule] : members)
    if (name == key) return rule;
  return nullptr;
}

// The extension object as parseExtensionObject reads it: one entry past each
// limit (kMaxLevels, kMaxExtensionAttributes) is kept so that going over it is still seen.
const KeepRule kLevelEntry{{{"bufferView", &kValue}, {"vertexCount", &kValue}, {"triangleCount", &kValue}, {"byteLength", &kValue}, {"error", &kValue}}};
const KeepRule kLevels{{}, false, &kLevelEntry, codec::kMaxLevels + 1};
const KeepRule kAttributes{{}, true, nullptr, kMaxExtensionAttributes + 1};
const KeepRule kExtension{{{"version", &kValue}, {"levels", &kLevels}, {"attributes", &kAttributes}}};

// Where a value sits on the way to the kept parts. Everything off that way is
// skipped by depth alone, with no frame.
enum class Place { Root, Meshes, Mesh, Primitives, Primitive, Extensions, Elements, Kept, Skip };

struct Frame {
  Frame(Place p, bool array) : place(p), isArray(array) {}
  Place place;
  bool isArray;
  uint64_t count = 0;  // elements or members seen so far
  std::string key;     // in an object: the member whose value comes next
  bool hasPrimitives = false;  // Mesh: a primitives array was seen
  KeptJson* target = nullptr;  // Kept: the container being filled
  const KeepRule* rule = nullptr;
};

// What a scan looks for: in a document, the extension objects and where the
// bufferViews and buffers arrays are; in one array's text, the wanted
// elements; or, in an extension object's own text, that object.
struct Target {
  const char* extensionName = nullptr;  // set: the extension objects, and where the two arrays are
  bool elementsOfRoot = false;          // set: the text is one array, whose wanted elements are kept
  const std::vector<uint32_t>* wanted = nullptr;
  KeepRule element;                     // what is kept of each wanted element
  const KeepRule* root = nullptr;       // set: the whole document is one kept value
};

class Scanner {
 public:
  // `at` is where the parser has read up to (TrackedIterator keeps it).
  Scanner(const Target& target, const char* const* at) : target_(target), at_(at) {}

  // nlohmann::json's SAX interface. Every handler returns true: a structural
  // error is noted and the scan goes on, so that text that is not JSON is
  // reported as that first, as a parsed tree would.
  bool null() { return scalar(KeptJson()); }
  bool boolean(bool v) {
    KeptJson k;
    k.type = KeptJson::Type::Boolean;
    k.boolean = v;
    return scalar(std::move(k));
  }
  bool number_integer(json::number_integer_t v) {
    if (v >= 0) return number_unsigned(static_cast<json::number_unsigned_t>(v));  // nlohmann sends these as unsigned anyway
    KeptJson k;
    k.type = KeptJson::Type::Negative;
    k.negativeValue = v;
    return scalar(std::move(k));
  }
  bool number_unsigned(json::number_unsigned_t v) {
    KeptJson k;
    k.type = KeptJson::Type::Unsigned;
    k.unsignedValue = v;
    return scalar(std::move(k));
  }
  bool number_float(json::number_float_t v, const json::string_t&) {
    KeptJson k;
    k.type = KeptJson::Type::Float;
    k.floatValue = v;
    return scalar(std::move(k));
  }
  bool string(json::string_t& v) {
    KeptJson k;
    k.type = KeptJson::Type::String;
    k.string = std::move(v);
    return scalar(std::move(k));
  }
  bool binary(json::binary_t&) { return scalar(KeptJson()); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool key(json::string_t& k) {
    if (skipDepth_ > 0) return true;
    if (frames_.size() == 1 && frames_.back().place == Place::Root && (k == "bufferViews" || k == "buffers")) {
      pendingRange_ = k == "bufferViews" ? &parts_.bufferViews : &parts_.buffers;
      *pendingRange_ = TextRange();  // a repeated key: the last one is read, as in a parsed tree
    } else if (frames_.size() == 1) {
      pendingRange_ = nullptr;
    }
    frames_.back().key = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) {
    notJson_ = true;
    return false;
  }

  bool notJson() const { return notJson_; }
  const Status& error() const { return error_.isOk() ? meshesError_ : error_; }
  GltfJsonParts& parts() { return parts_; }
  std::map<uint32_t, KeptJson>& elements() { return elements_; }
  KeptJson& root() { return root_; }

 private:
  void fail(const std::string& where, const std::string& what) {
    if (error_.isOk()) error_ = parseError(where, what);
  }
  // A failure inside the top-level meshes value, which a later meshes key replaces.
  void failInMeshes(const std::string& where, const std::string& what) {
    if (meshesError_.isOk()) meshesError_ = parseError(where, what);
  }
  // A top-level meshes value begins. A repeated key (glTF forbids them) is
  // read as a parsed tree reads it: the last value alone counts.
  void startMeshes() {
    parts_.extensions.clear();
    meshesError_ = Status::ok();
  }
  std::string meshName() const { return "meshes[" + std::to_string(meshIndex_) + "]"; }

  enum class Shape { Scalar, Array, Object };
  // The way to the extension objects: meshes is an array, each mesh an object
  // with a primitives array, each primitive and its extensions objects. Notes
  // a value of the wrong shape there (a primitive or extensions that is not an
  // object is only not progressive); returns whether to walk into the value.
  bool onTheWay(Place place, Shape shape) {
    switch (place) {
      case Place::Meshes:
        startMeshes();
        if (shape != Shape::Array) failInMeshes("meshes", "is not an array");
        return shape == Shape::Array;
      case Place::Mesh:
        if (shape != Shape::Object) failInMeshes(meshName(), "has no primitives array");
        return shape == Shape::Object;
      case Place::Primitives:
        if (shape != Shape::Array) failInMeshes(meshName(), "has no primitives array");
        else frames_.back().hasPrimitives = true;
        return shape == Shape::Array;
      case Place::Primitive:
      case Place::Extensions:
        return shape == Shape::Object;
      default:
        return false;
    }
  }

  // Where the next value goes: its place, and for a kept value the rule.
  Place childPlace(const KeepRule*& rule) {
    Frame& f = frames_.back();
    const uint64_t index = f.count++;
    rule = nullptr;
    switch (f.place) {
      case Place::Root:
        if (target_.extensionName && f.key == "meshes") return Place::Meshes;
        return Place::Skip;
      case Place::Meshes:
        if (index > UINT32_MAX) return Place::Skip;
        meshIndex_ = static_cast<uint32_t>(index);
        return Place::Mesh;
      case Place::Mesh:
        return f.key == "primitives" ? Place::Primitives : Place::Skip;
      case Place::Primitives:
        if (index > UINT32_MAX) return Place::Skip;
        primitiveIndex_ = static_cast<uint32_t>(index);
        return Place::Primitive;
      case Place::Primitive:
        return f.key == "extensions" ? Place::Extensions : Place::Skip;
      case Place::Extensions:
        if (f.key != target_.extensionName) return Place::Skip;
        rule = &kExtension;
        return Place::Kept;
      case Place::Elements:
        if (index > UINT32_MAX || !std::binary_search(target_.wanted->begin(), target_.wanted->end(), uint32_t(index)))
          return Place::Skip;
        elementIndex_ = static_cast<uint32_t>(index);
        rule = &target_.element;
        return Place::Kept;
      case Place::Kept:
        if (index >= f.rule->maxEntries) return Place::Skip;
        rule = f.isArray ? f.rule->element : f.rule->memberRule(f.key);
        return rule ? Place::Kept : Place::Skip;
      case Place::Skip:
        break;  // never a frame
    }
    return Place::Skip;
  }

  // A value that is not an array or object.
  bool scalar(KeptJson&& v) {
    if (skipDepth_ > 0) return true;
    if (frames_.empty()) {
      if (target_.root) root_ = std::move(v);
      else fail("glTF JSON", "is not an object");
      return true;
    }
    const KeepRule* rule = nullptr;
    const Place place = childPlace(rule);
    if (place != Place::Kept) onTheWay(place, Shape::Scalar);
    else if (frames_.back().place != Place::Elements) insert(std::move(v));  // an element that is not an object stays absent
    return true;
  }

  // The value just classified as kept, put in its place; returns where it is.
  KeptJson* insert(KeptJson&& v) {
    Frame& f = frames_.back();
    if (f.place == Place::Kept) {
      KeptJson& slot = f.isArray ? f.target->elements.emplace_back() : f.target->member(std::move(f.key));
      slot = std::move(v);
      return &slot;
    }
    if (f.place == Place::Extensions) {
      // A repeated key (glTF forbids them) replaces the primitive's earlier object.
      std::vector<FoundExtension>& found = parts_.extensions;
      if (found.empty() || found.back().mesh != meshIndex_ || found.back().primitive != primitiveIndex_)
        found.push_back({meshIndex_, primitiveIndex_, KeptJson()});
      found.back().object = std::move(v);
      return &found.back().object;
    }
    KeptJson& slot = elements_[elementIndex_];  // Elements
    slot = std::move(v);
    return &slot;
  }

  bool open(bool isArray) {
    if (skipDepth_ > 0) {
      ++skipDepth_;
      return true;
    }
    if (frames_.empty()) {
      if (target_.root) {
        root_.type = isArray ? KeptJson::Type::Array : KeptJson::Type::Object;
        frames_.emplace_back(Place::Kept, isArray);
        frames_.back().target = &root_;
        frames_.back().rule = target_.root;
      } else if (target_.elementsOfRoot) {
        if (isArray) frames_.emplace_back(Place::Elements, true);
        else skipDepth_ = 1;
      } else {
        if (isArray) fail("glTF JSON", "is not an object");
        frames_.emplace_back(Place::Root, isArray);
      }
      return true;
    }
    if (pendingRange_ && isArray && frames_.size() == 1) pendingRange_->begin = *at_ - 1;  // the parser has just read '['

    const KeepRule* rule = nullptr;
    const Place place = childPlace(rule);
    // Root and Elements are only ever the first frame, so onTheWay skips them as it skips Skip.
    const bool wanted = place == Place::Kept || onTheWay(place, isArray ? Shape::Array : Shape::Object);
    if (!wanted || (place == Place::Kept && frames_.back().place == Place::Elements && isArray)) {
      skipDepth_ = 1;  // skipped whole, as is an element that is not an object
      return true;
    }
    Frame f{place, isArray};
    if (place == Place::Kept) {
      f.rule = rule;
      KeptJson container;
      container.type = isArray ? KeptJson::Type::Array : KeptJson::Type::Object;
      f.target = insert(std::move(container));
    }
    frames_.push_back(std::move(f));
    return true;
  }

  bool close() {
    if (skipDepth_ > 0) {
      if (--skipDepth_ == 0 && pendingRange_ && pendingRange_->begin && frames_.size() == 1) {
        pendingRange_->end = *at_;  // just past ']'
        pendingRange_ = nullptr;
      }
      return true;
    }
    const Frame f = std::move(frames_.back());
    frames_.pop_back();
    if (f.place == Place::Mesh && !f.hasPrimitives) failInMeshes(meshName(), "has no primitives array");
    return true;
  }

  const Target& target_;
  const char* const* at_;
  TextRange* pendingRange_ = nullptr;  // the top-level array whose text is being found
  std::vector<Frame> frames_;
  size_t skipDepth_ = 0;  // open containers inside a skipped value
  uint32_t meshIndex_ = 0, primitiveIndex_ = 0, elementIndex_ = 0;
  bool notJson_ = false;
  Status error_, meshesError_;
  GltfJsonParts parts_;
  std::map<uint32_t, KeptJson> elements_;
  KeptJson root_;
};

// A pointer into the text that also tells the scanner how far the parser has
// read, for the text ranges of the top-level arrays.
struct TrackedIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  const char* p;
  const char** at;
  reference operator*() const { return *p; }
  TrackedIterator& operator++() {
    *at = ++p;
    return *this;
  }
  bool operator==(const TrackedIterator& o) const { return p == o.p; }
  bool operator!=(const TrackedIterator& o) const { return p != o.p; }
};

// Scans the text; the status says whether it is JSON and the shape right.
template <class Use>
Status scan(const Target& target, const char* begin, const char* end, const std::string& where, Use use) {
  const char* at = begin;
  Scanner scanner(target, &at);
  const bool parsed = json::sax_parse(TrackedIterator{begin, &at}, TrackedIterator{end, &at}, &scanner);
  if (!parsed || scanner.notJson()) return parseError(where, "not valid JSON");
  PWMESH_RETURN_IF_ERROR(scanner.error());
  use(scanner);
  return Status::ok();
}

}  // namespace

Result<GltfJsonParts> findGltfJsonParts(const char* begin, const char* end, const char* extensionName) {
  Target target;
  target.extensionName = extensionName;
  GltfJsonParts parts;
  PWMESH_RETURN_IF_ERROR(scan(target, begin, end, "glTF JSON", [&](Scanner& s) { parts = std::move(s.parts()); }));
  return parts;
}

Result<std::map<uint32_t, KeptJson>> findArrayElements(TextRange array, const std::vector<uint32_t>& wanted, const std::vector<std::string>& keys) {
  std::map<uint32_t, KeptJson> out;
  if (!array.begin || wanted.empty()) return out;
  Target target;
  target.elementsOfRoot = true;
  target.wanted = &wanted;
  for (const std::string& k : keys) target.element.members.emplace_back(k, &kValue);
  PWMESH_RETURN_IF_ERROR(scan(target, array.begin, array.end, "glTF JSON", [&](Scanner& s) { out = std::move(s.elements()); }));
  return out;
}

Result<KeptJson> parseExtensionText(const char* begin, const char* end, const std::string& where) {
  Target target;
  target.root = &kExtension;
  KeptJson out;
  PWMESH_RETURN_IF_ERROR(scan(target, begin, end, where, [&](Scanner& s) { out = std::move(s.root()); }));
  return out;
}

}  // namespace pwmesh::detail
