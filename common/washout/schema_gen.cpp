// motioncue-schema-gen: turns the parameter declaration (configs/schema/washout.yaml) into the
// schema's table, a C++ initializer list that param_schema.cpp includes. Run by the build; a
// mistake in the declaration fails the build with the file, the line and the field.
//
//   motioncue-schema-gen SCHEMA.yaml OUT.inc
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct SchemaError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Pair {
  std::string name, suffix, rotation;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const {
    std::ostringstream os;
    os << file_ << ":" << (at.Mark().line + 1) << ": " << field << ": " << what;
    throw SchemaError(os.str());
  }

  YAML::Node need(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, where + "." + key, "is missing");
    return n;
  }

  std::string text(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = need(map, key, where);
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, where + "." + key, "needs a non-empty text");
    return n.Scalar();
  }

  double number(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = need(map, key, where);
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(n, where + "." + key,
           "needs a finite number, not '" + (n.IsScalar() ? n.Scalar() : "") + "'");
    return v;
  }

  void only(const YAML::Node& map, const std::set<std::string>& known,
            const std::string& where) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (known.count(k) == 0) fail(kv.first, where + "." + k, "is not a field of a parameter");
    }
  }

 private:
  std::string file_;
};

std::string literal(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// "{n}" -> index + 1, "{i}" -> index, "{s}" -> the pair's suffix, "{r}" -> its rotation.
std::string expand(std::string s, const Pair& p, int index) {
  const std::pair<std::string, std::string> subs[] = {{"{n}", std::to_string(index + 1)},
                                                      {"{i}", std::to_string(index)},
                                                      {"{s}", p.suffix},
                                                      {"{r}", p.rotation}};
  for (const auto& [from, to] : subs)
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at))
      s.replace(at, from.size(), to);
  return s;
}

bool identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

struct Member {
  std::string name;
  int element = -1;  // member[element], or -1 for a scalar (or an array with count)
};

Member member_of(const Reader& r, const YAML::Node& map, const std::string& where) {
  const std::string m = r.text(map, "member", where);
  Member out;
  out.name = m;
  if (const auto open = m.find('['); open != std::string::npos) {
    out.name = m.substr(0, open);
    const std::string idx = m.substr(open + 1);
    if (idx.size() < 2 || idx.back() != ']' ||
        idx.find_first_not_of("0123456789") != idx.size() - 1)
      r.fail(map["member"], where + ".member", "needs NAME or NAME[INDEX], not '" + m + "'");
    out.element = std::stoi(idx.substr(0, idx.size() - 1));
  }
  if (!identifier(out.name))
    r.fail(map["member"], where + ".member", "is not a ChannelParams member name: '" + m + "'");
  return out;
}

std::vector<Pair> pairs_of(const Reader& r, const YAML::Node& root) {
  const YAML::Node list = r.need(root, "pairs", "schema");
  if (!list.IsSequence() || list.size() == 0) r.fail(list, "pairs", "needs a list of pairs");
  std::vector<Pair> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "pairs[" + std::to_string(i) + "]";
    out.push_back({r.text(list[i], "name", where), r.text(list[i], "suffix", where),
                   r.text(list[i], "rotation", where)});
  }
  return out;
}

// The table's rows and keys, pair by pair.
struct Table {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::set<std::string>> keys;
};

// One parameter's rows, for every pair it applies to, appended to its pair's.
void parameter(const Reader& r, const YAML::Node& p, std::size_t number,
               const std::vector<Pair>& pairs, Table& table) {
  const std::string where = "parameters[" + std::to_string(number) + "]";
  if (!p.IsMap()) r.fail(p, where, "needs the fields of a parameter");
  r.only(p,
         {"key", "member", "count", "symbol", "unit", "scale_to_si", "min", "max", "rate", "pairs",
          "description"},
         where);
  const std::string key = r.text(p, "key", where), symbol = r.text(p, "symbol", where);
  const std::string unit = r.text(p, "unit", where), desc = r.text(p, "description", where);
  const Member m = member_of(r, p, where);
  const double lo = r.number(p, "min", where), hi = r.number(p, "max", where);
  const double rate = r.number(p, "rate", where);
  if (!(lo <= hi)) r.fail(p["max"], where + ".max", "is below min");
  if (!(rate > 0)) r.fail(p["rate"], where + ".rate", "needs a positive rate limit");
  std::string to_si;
  if (r.text(p, "scale_to_si", where) == "deg") {
    to_si = "kDegToRad";
  } else {
    const double k = r.number(p, "scale_to_si", where);
    if (!(k > 0)) r.fail(p["scale_to_si"], where + ".scale_to_si", "needs a positive scale");
    to_si = number_text(k);
  }
  int count = 1;
  if (p["count"]) {
    count = static_cast<int>(r.number(p, "count", where));
    if (count < 1 || m.element >= 0)
      r.fail(p["count"], where + ".count", "needs a positive whole number and a member without []");
  }
  std::set<std::string> applies;
  if (const YAML::Node only = p["pairs"]) {
    if (!only.IsSequence()) r.fail(only, where + ".pairs", "needs a list of pair names");
    for (const auto& n : only) {
      bool known = false;
      for (const auto& pr : pairs) known = known || pr.name == n.Scalar();
      if (!known) r.fail(n, where + ".pairs", "names no pair: '" + n.Scalar() + "'");
      applies.insert(n.Scalar());
    }
  }
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    if (!applies.empty() && applies.count(pairs[c].name) == 0) continue;
    for (int i = 0; i < count; ++i) {
      const bool array = m.element >= 0 || p["count"];
      const int element = m.element >= 0 ? m.element : i;
      const std::string k = expand(key, pairs[c], i);
      if (!table.keys[c].insert(k).second)
        r.fail(p["key"], where + ".key", "declares " + pairs[c].name + "." + k + " twice");
      std::ostringstream row;
      row << "{" << c << ", " << literal(k) << ", " << literal(expand(symbol, pairs[c], i)) << ", "
          << literal(unit) << ", " << to_si << ", " << number_text(lo) << ", " << number_text(hi)
          << ", " << number_text(rate) << ", " << literal(expand(desc, pairs[c], i))
          << ", place(&ChannelParams::" << m.name;
      if (array) row << ", " << element;
      row << ")},";
      table.rows[c].push_back(row.str());
    }
  }
}

std::string generate(const std::string& file) {
  const Reader r(file);
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw SchemaError(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (r.number(root, "version", "schema") != 1)
    r.fail(root["version"], "version", "this generator reads version 1");
  const std::vector<Pair> pairs = pairs_of(r, root);
  const YAML::Node params = r.need(root, "parameters", "schema");
  if (!params.IsSequence()) r.fail(params, "parameters", "needs a list of parameters");
  Table table{std::vector<std::vector<std::string>>(pairs.size()),
              std::vector<std::set<std::string>>(pairs.size())};
  for (std::size_t i = 0; i < params.size(); ++i) parameter(r, params[i], i, pairs, table);

  std::ostringstream out;
  out << "// Generated from " << file << " by motioncue-schema-gen: edit that file, not this.\n"
      << "constexpr const char* kSchemaPairs[] = {";
  for (const auto& pr : pairs) out << literal(pr.name) << ", ";
  out << "};\nconstexpr SchemaRow kSchemaRows[] = {\n";
  for (const auto& pair_rows : table.rows)
    for (const auto& row : pair_rows) out << "    " << row << "\n";
  out << "};\n";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: motioncue-schema-gen SCHEMA.yaml OUT.inc\n";
    return 2;
  }
  try {
    const std::string text = generate(argv[1]);
    std::ofstream out(argv[2]);
    out << text;
    if (!out.flush()) throw SchemaError(std::string(argv[2]) + ": cannot be written");
  } catch (const SchemaError& e) {
    std::cerr << "motioncue-schema-gen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
