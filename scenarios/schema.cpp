#include "scenarios/schema.hpp"

#include <algorithm>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/geometry.hpp"
#include "scenarios/schema_yaml.hpp"

namespace totalsim::scenarios::schema {
namespace {

using yaml_reader::Context;
using yaml_reader::Describe;
using yaml_reader::Indexed;
using yaml_reader::Join;
using yaml_reader::MapIn;

/// "a, b, c" (or with another separator) of the words.
template <typename Words>
std::string Joined(const Words& words, const char* separator) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : separator) + std::string(w.word);
  return out;
}

/// True when the key applies to a map whose Discriminator word is type (null: no
/// discriminator, or not read yet).
bool Applies(const Key& k, const char* type) {
  return k.types == nullptr || (type != nullptr && std::string_view(type) == k.types);
}

/// A visitor that does nothing; the others override what they need.
class NoOp {
 public:
  template <typename T>
  void Number(const char*, T&, const Key&) {}
  template <typename T>
  void AngleDeg(const char*, T&, const Key&) {}
  template <typename T>
  void Integer(const char*, T&, const Key&) {}
  template <typename T>
  void Uint64(const char*, T&, const Key&) {}
  template <typename T>
  void String(const char*, T&, const Key&) {}
  template <typename T>
  void Bool(const char*, T&, const Key&) {}
  template <typename T>
  void Vector(const char*, T&, const Key&) {}
  template <typename E, typename W>
  void Enum(const char*, E&, const W&, const Key&) {}
  template <typename E, typename W>
  void Discriminator(const char*, E&, const W&, const Key&) {}
  template <typename T>
  void Points(const char*, T&, const Key&) {}
  template <typename T>
  void Polygons(const char*, T&, const Key&) {}
  template <typename T, typename B>
  void Snapshots(const char*, T&, B&, const Key&) {}
  template <typename F>
  void Flags(const char*, const F&, const Key&) {}
  template <typename Fn>
  void Map(const char*, const Key&, Fn&&) {}
  template <typename T, typename Fn>
  void ListOfMaps(const char*, T&, const Key&, Fn&&) {}
  template <typename T, typename Fn>
  void OptionalSection(const char*, T&, const Key&, const char*, Fn&&) {}
  template <typename T>
  void Internal(const char*, T&) {}
};

/// Pass 1 of a map: reads its Discriminator (the obstacle type), which decides its keys.
class DiscriminatorReader : public NoOp {
 public:
  DiscriminatorReader(const Context& ctx, const YAML::Node& node, const std::string& path)
      : ctx_(ctx), node_(node), path_(path) {}
  using NoOp::Discriminator;
  template <typename E>
  void Discriminator(const char* key, E& out, const std::vector<Word<E>>& words, const Key&) {
    if (!node_.IsMap()) ctx_.Fail(path_, "expected a map of keys, got " + Describe(node_));
    const YAML::Node child = node_[key];
    if (!child.IsDefined()) {
      ctx_.Fail(Join(path_, key), "required key is missing (" + Joined(words, " or ") + ")");
    }
    out = yaml_reader::ReadEnum<E>(ctx_, child, Join(path_, key), words);
    for (const auto& w : words) {
      if (w.value == out) word_ = w.word;
    }
  }
  const char* word() const { return word_; }

 private:
  const Context& ctx_;
  const YAML::Node& node_;
  const std::string& path_;
  const char* word_ = nullptr;
};

/// Pass 2: the keys the map may hold, in list order.
class KeyCollector {
 public:
  explicit KeyCollector(const char* type) : type_(type) {}
  template <typename T>
  void Number(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void AngleDeg(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void Integer(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void Uint64(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void String(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void Bool(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void Vector(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename E, typename W>
  void Enum(const char* key, E&, const W&, const Key& k) {
    Add(key, k);
  }
  template <typename E, typename W>
  void Discriminator(const char* key, E&, const W&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void Points(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T>
  void Polygons(const char* key, T&, const Key& k) {
    Add(key, k);
  }
  template <typename T, typename B>
  void Snapshots(const char* key, T&, B&, const Key& k) {
    Add(key, k);
  }
  template <typename F>
  void Flags(const char* key, const F&, const Key& k) {
    Add(key, k);
  }
  template <typename Fn>
  void Map(const char* key, const Key& k, Fn&&) {
    Add(key, k);
  }
  template <typename T, typename Fn>
  void ListOfMaps(const char* key, T&, const Key& k, Fn&&) {
    Add(key, k);
  }
  template <typename T, typename Fn>
  void OptionalSection(const char* key, T&, const Key& k, const char*, Fn&&) {
    Add(key, k);
  }
  template <typename T>
  void Internal(const char*, T&) {}
  std::vector<std::string> keys() && { return std::move(keys_); }

 private:
  void Add(const char* key, const Key& k) {
    if (Applies(k, type_)) keys_.emplace_back(key);
  }
  const char* type_;
  std::vector<std::string> keys_;
};

template <typename Fn>
void ReadMap(const Context& ctx, const YAML::Node& node, const std::string& path, Fn&& fn);

/// Pass 3: reads every key that is present into its member.
class Reader {
 public:
  Reader(const Context& ctx, const MapIn& in, const char* type) : ctx_(ctx), in_(in), type_(type) {}

  template <typename T>
  void Number(const char* key, T& out, const Key& k) {
    if (auto n = Get(key, k)) out = yaml_reader::ReadDouble(ctx_, *n, in_.PathOf(key));
  }
  /// A `_deg` key into a field in radians.
  template <typename T>
  void AngleDeg(const char* key, T& out_rad, const Key& k) {
    if (auto n = Get(key, k))
      out_rad = DegToRad(yaml_reader::ReadDouble(ctx_, *n, in_.PathOf(key)));
  }
  template <typename T>
  void Integer(const char* key, T& out, const Key& k) {
    if (auto n = Get(key, k)) out = yaml_reader::ReadInt(ctx_, *n, in_.PathOf(key));
  }
  void Uint64(const char* key, std::uint64_t& out, const Key& k) {
    if (auto n = Get(key, k)) out = yaml_reader::ReadUint64(ctx_, *n, in_.PathOf(key));
  }
  void String(const char* key, std::string& out, const Key& k) {
    if (auto n = Get(key, k)) out = yaml_reader::ReadString(ctx_, *n, in_.PathOf(key));
  }
  void Bool(const char* key, bool& out, const Key& k) {
    if (auto n = Get(key, k)) out = yaml_reader::ReadBool(ctx_, *n, in_.PathOf(key));
  }
  template <typename T>
  void Vector(const char* key, T& out, const Key& k) {
    if (auto n = Get(key, k)) {
      out = yaml_reader::ReadVector<T::RowsAtCompileTime>(ctx_, *n, in_.PathOf(key));
    }
  }
  template <typename E>
  void Enum(const char* key, E& out, const std::vector<Word<E>>& words, const Key& k) {
    if (auto n = Get(key, k)) out = yaml_reader::ReadEnum<E>(ctx_, *n, in_.PathOf(key), words);
  }
  /// Read by DiscriminatorReader already.
  template <typename E>
  void Discriminator(const char*, E&, const std::vector<Word<E>>&, const Key&) {}

  void Points(const char* key, std::vector<Eigen::Vector2d>& out, const Key& k) {
    auto n = Get(key, k);
    if (!n) return;
    const std::string path = in_.PathOf(key);
    const YAML::Node list = yaml_reader::RequireList(ctx_, *n, path);
    out.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      out.push_back(yaml_reader::ReadVector<2>(ctx_, list[i], Indexed(path, i)));
    }
  }
  void Polygons(const char* key, std::vector<std::vector<Eigen::Vector2d>>& out, const Key& k) {
    auto n = Get(key, k);
    if (!n) return;
    const std::string path = in_.PathOf(key);
    const YAML::Node polygons = yaml_reader::RequireList(ctx_, *n, path);
    out.clear();
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const std::string polygon_path = Indexed(path, i);
      const YAML::Node vertices = yaml_reader::RequireList(ctx_, polygons[i], polygon_path);
      std::vector<Eigen::Vector2d> polygon;
      for (std::size_t j = 0; j < vertices.size(); ++j) {
        polygon.push_back(yaml_reader::ReadVector<2>(ctx_, vertices[j], Indexed(polygon_path, j)));
      }
      out.push_back(std::move(polygon));
    }
  }
  /// Times in seconds, or the word end (sets at_end); given, the list replaces both defaults.
  void Snapshots(const char* key, std::vector<double>& times_s, bool& at_end, const Key& k) {
    auto n = Get(key, k);
    if (!n) return;
    const std::string path = in_.PathOf(key);
    const YAML::Node list = yaml_reader::RequireList(ctx_, *n, path);
    times_s.clear();
    at_end = false;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      if (item.IsScalar() && item.Scalar() == "end") {
        at_end = true;
      } else if (double t = 0.0; YAML::convert<double>::decode(item, t)) {
        times_s.push_back(t);
      } else {
        ctx_.Fail(Indexed(path, i),
                  "expected a time in seconds or the word end, got " + Describe(item));
      }
    }
  }
  /// The listed words set their flags, the others are cleared; no value: all cleared.
  void Flags(const char* key, const std::vector<Flag<bool>>& flags, const Key& k) {
    auto n = Get(key, k);
    if (!n) return;
    const std::string path = in_.PathOf(key);
    for (const auto& f : flags) *f.flag = false;
    if (!n->IsNull()) yaml_reader::RequireList(ctx_, *n, path);
    const std::string allowed = Joined(flags, ", ");
    for (std::size_t i = 0; n->IsSequence() && i < n->size(); ++i) {
      const YAML::Node item = (*n)[i];
      bool found = false;
      for (const auto& f : flags) {
        if (item.IsScalar() && item.Scalar() == f.word) *f.flag = found = true;
      }
      if (!found) ctx_.Fail(Indexed(path, i), Describe(item) + " is not one of " + allowed);
    }
  }
  template <typename Fn>
  void Map(const char* key, const Key& k, Fn&& fn) {
    if (auto n = Get(key, k)) ReadMap(ctx_, *n, in_.PathOf(key), fn);
  }
  template <typename T, typename Fn>
  void ListOfMaps(const char* key, std::vector<T>& items, const Key& k, Fn&& fn) {
    auto n = Get(key, k);
    if (!n) return;
    const std::string path = in_.PathOf(key);
    if (k.null_ok && n->IsNull()) return;
    const YAML::Node list = yaml_reader::RequireList(ctx_, *n, path);
    items.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      T item{};
      ReadMap(ctx_, list[i], Indexed(path, i), [&](auto& v) { fn(v, item); });
      items.push_back(std::move(item));
    }
  }
  /// Present (even empty): engaged with the keys given, unless enabled_key says false.
  template <typename T, typename Fn>
  void OptionalSection(const char* key, std::optional<T>& out, const Key& k,
                       const char* enabled_key, Fn&& fn) {
    auto n = Get(key, k);
    if (!n) return;
    T value{};
    bool enabled = true;
    ReadMap(ctx_, *n, in_.PathOf(key), [&](auto& v) {
      if (enabled_key != nullptr) v.Bool(enabled_key, enabled, Key{});
      fn(v, value);
    });
    if (enabled) {
      out = std::move(value);
    } else {
      out.reset();
    }
  }
  template <typename T>
  void Internal(const char*, T&) {}

 private:
  std::optional<YAML::Node> Get(const char* key, const Key& k) const {
    if (!Applies(k, type_)) return std::nullopt;
    if (k.required) return in_.Require(key);
    return in_.Get(key);
  }

  const Context& ctx_;
  const MapIn& in_;
  const char* type_;
};

template <typename Fn>
void ReadMap(const Context& ctx, const YAML::Node& node, const std::string& path, Fn&& fn) {
  DiscriminatorReader discriminator(ctx, node, path);
  fn(discriminator);
  KeyCollector collector(discriminator.word());
  fn(collector);
  const MapIn in(ctx, node, path, std::move(collector).keys());
  Reader reader(ctx, in, discriminator.word());
  fn(reader);
}

/// The key reference and the renamed fields, from a default scenario.
class Reference {
 public:
  explicit Reference(std::string prefix, bool discriminated = false)
      : prefix_(std::move(prefix)), discriminated_(discriminated) {}

  template <typename T>
  void Number(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T>
  void AngleDeg(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T>
  void Integer(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T>
  void Uint64(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T>
  void String(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T>
  void Bool(const char* key, T&, const Key& k) {
    Row(key, k, "true, false");
  }
  template <typename T>
  void Vector(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename E, typename W>
  void Enum(const char* key, E&, const W& words, const Key& k) {
    Row(key, k, Joined(words, ", "));
  }
  template <typename E, typename W>
  void Discriminator(const char* key, E&, const W& words, const Key& k) {
    discriminated_ = true;
    Row(key, k, Joined(words, ", "));
  }
  template <typename T>
  void Points(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T>
  void Polygons(const char* key, T&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename T, typename B>
  void Snapshots(const char* key, T&, B&, const Key& k) {
    Row(key, k, k.range);
  }
  template <typename F>
  void Flags(const char* key, const F& flags, const Key& k) {
    Row(key, k, "list of " + Joined(flags, ", "));
  }
  template <typename Fn>
  void Map(const char* key, const Key& k, Fn&& fn) {
    Rename(key, k);
    Reference child(prefix_ + key + ".");
    fn(child);
    Take(child);
  }
  template <typename T, typename Fn>
  void ListOfMaps(const char* key, const std::vector<T>&, const Key& k, Fn&& fn) {
    Row(key, k, k.range);
    Reference child(prefix_ + key + "[0].");
    const T item{};
    fn(child, item);
    Take(child);
  }
  template <typename T, typename Fn>
  void OptionalSection(const char* key, const std::optional<T>&, const Key& k,
                       const char* enabled_key, Fn&& fn) {
    Rename(key, k);
    Reference child(prefix_ + key + ".");
    if (enabled_key != nullptr) child.Row(enabled_key, Key{}, "true, false");
    const T item{};
    fn(child, item);
    Take(child);
  }
  template <typename T>
  void Internal(const char*, T&) {}

  std::vector<KeyInfo> rows;
  std::vector<std::pair<std::string, std::string>> renames;

 private:
  void Row(const char* key, const Key& k, std::string range) {
    Rename(key, k);
    KeyInfo info;
    info.path = prefix_ + key;
    info.range = std::move(range);
    if (discriminated_) info.types = k.types != nullptr ? k.types : "both";
    info.required = k.required;
    rows.push_back(std::move(info));
  }
  void Rename(const char* key, const Key& k) {
    if (k.validated_as == nullptr) return;
    const std::pair<std::string, std::string> rename{k.validated_as, key};
    if (std::find(renames.begin(), renames.end(), rename) == renames.end()) {
      renames.push_back(rename);
    }
  }
  void Take(Reference& child) {
    rows.insert(rows.end(), child.rows.begin(), child.rows.end());
    for (const auto& rename : child.renames) {
      if (std::find(renames.begin(), renames.end(), rename) == renames.end()) {
        renames.push_back(rename);
      }
    }
  }

  std::string prefix_;
  bool discriminated_;
};

const Reference& TheReference() {
  static const Reference reference = [] {
    Reference r("");
    const Scenario defaults;
    VisitScenario(r, defaults);
    return r;
  }();
  return reference;
}

}  // namespace

void ReadScenario(const Context& ctx, const YAML::Node& root, Scenario& s) {
  ReadMap(ctx, root, "", [&](auto& v) { VisitScenario(v, s); });
}

std::vector<KeyInfo> KeyReference() { return TheReference().rows; }

std::vector<std::pair<std::string, std::string>> ValidatedNames() { return TheReference().renames; }

}  // namespace totalsim::scenarios::schema
