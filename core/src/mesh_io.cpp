#include "fingerforge/mesh_io.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/units.hpp"

namespace ff {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) { throw InputError(name + ": " + what); }
[[noreturn]] void fail_line(const std::string& name, std::size_t line, const std::string& what) {
  throw InputError(name + ":" + std::to_string(line) + ": " + what);
}

void check_finite(const Vec3& v, const std::string& name, const std::string& where) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z()))
    fail(name, where + " has a NaN or infinite coordinate; finite numbers were expected");
}

MeshFile parse_stl_binary(std::string_view bytes, const std::string& name) {
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  MeshFile out;
  out.format = MeshFormat::StlBinary;
  out.triangles_in_file = n;
  TriMesh& m = out.mesh;
  m.vertices.reserve(std::size_t{n} * 3);
  m.triangles.reserve(n);
  const char* p = bytes.data() + 84;
  for (std::uint32_t i = 0; i < n; ++i, p += 50) {
    float f[12];
    std::memcpy(f, p, sizeof f);
    for (int k = 0; k < 3; ++k) {
      const Vec3 v(f[3 + 3 * k], f[4 + 3 * k], f[5 + 3 * k]);
      check_finite(v, name, "facet " + std::to_string(i + 1));
      m.vertices.push_back(v * units::kMmToM);
    }
    m.triangles.push_back({int(3 * i), int(3 * i + 1), int(3 * i + 2)});
  }
  return out;
}

// A tokenizer over ASCII STL that remembers the line of each token.
class Tokens {
 public:
  Tokens(std::string_view s) : s_(s) {}
  bool next(std::string_view& tok) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= s_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    tok = s_.substr(start, pos_ - start);
    return true;
  }
  std::size_t line() const { return line_; }
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

// 'tok' with quotes; built by appending (GCC 12 warns falsely on "'" + std::string).
std::string quoted(std::string_view tok) {
  std::string q;
  q.reserve(tok.size() + 2);
  q.push_back('\'');
  q.append(tok);
  q.push_back('\'');
  return q;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

double parse_number(std::string_view tok, const std::string& name, std::size_t line) {
  double v = 0;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e)
    fail_line(name, line, quoted(tok) + " is not a number; a coordinate was expected");
  if (!std::isfinite(v)) fail_line(name, line, "NaN or infinite coordinate; finite numbers were expected");
  return v;
}

MeshFile parse_stl_ascii(std::string_view bytes, const std::string& name) {
  MeshFile out;
  out.format = MeshFormat::StlAscii;
  TriMesh& m = out.mesh;
  Tokens t(bytes);
  std::string_view tok;
  t.next(tok);  // "solid"
  t.skip_line();  // the solid's name, if any
  auto expect = [&](std::string_view word, const char* context) {
    if (!t.next(tok)) fail_line(name, t.line(), std::string("file ends early; '") + std::string(word) + "' expected " + context);
    if (!iequals(tok, word))
      fail_line(name, t.line(), quoted(tok) + " found where '" + std::string(word) + "' was expected " + context);
  };
  bool ended = false;
  while (t.next(tok)) {
    if (iequals(tok, "endsolid")) {
      ended = true;
      break;
    }
    if (!iequals(tok, "facet"))
      fail_line(name, t.line(), quoted(tok) + " found where 'facet' or 'endsolid' was expected");
    const std::size_t facet_line = t.line();
    expect("normal", "after 'facet'");
    for (int k = 0; k < 3; ++k) {
      if (!t.next(tok)) fail_line(name, t.line(), "file ends inside a facet normal");
      parse_number(tok, name, t.line());
    }
    expect("outer", "to open the facet's loop");
    expect("loop", "after 'outer'");
    int nverts = 0;
    while (true) {
      if (!t.next(tok)) fail_line(name, t.line(), "file ends inside a facet; 'endloop' expected");
      if (iequals(tok, "endloop")) break;
      if (!iequals(tok, "vertex"))
        fail_line(name, t.line(), quoted(tok) + " found where 'vertex' or 'endloop' was expected");
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        if (!t.next(tok)) fail_line(name, t.line(), "file ends inside a vertex");
        v[k] = parse_number(tok, name, t.line());
      }
      ++nverts;
      if (nverts <= 3) m.vertices.push_back(v * units::kMmToM);
    }
    if (nverts != 3)
      fail_line(name, facet_line, "facet has " + std::to_string(nverts) + " vertices; exactly 3 were expected");
    expect("endfacet", "to close the facet");
    const int base = static_cast<int>(m.vertices.size()) - 3;
    m.triangles.push_back({base, base + 1, base + 2});
  }
  if (!ended) fail_line(name, t.line(), "file ends without 'endsolid'");
  out.triangles_in_file = m.triangles.size();
  return out;
}

MeshFile parse_obj(std::string_view bytes, const std::string& name) {
  MeshFile out;
  out.format = MeshFormat::Obj;
  TriMesh& m = out.mesh;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    Tokens t(line);
    std::string_view tok;
    if (!t.next(tok)) continue;
    if (tok == "v") {
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        if (!t.next(tok)) fail_line(name, line_no, "vertex with fewer than 3 coordinates");
        v[k] = parse_number(tok, name, line_no);
      }
      m.vertices.push_back(v * units::kMmToM);
    } else if (tok == "f") {
      std::vector<int> idx;
      while (t.next(tok)) {
        const std::string_view first = tok.substr(0, tok.find('/'));
        long i = 0;
        auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), i);
        if (ec != std::errc() || ptr != first.data() + first.size() || i == 0)
          fail_line(name, line_no, quoted(tok) + " is not a vertex index");
        const long n = static_cast<long>(m.vertices.size());
        const long resolved = i > 0 ? i - 1 : n + i;
        if (resolved < 0 || resolved >= n)
          fail_line(name, line_no, "vertex index " + std::to_string(i) + " out of range (" + std::to_string(n) + " vertices so far)");
        idx.push_back(static_cast<int>(resolved));
      }
      if (idx.size() < 3) fail_line(name, line_no, "face with fewer than 3 vertices");
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k], idx[k + 1]});
    } else if (tok == "vn" || tok == "vt" || tok == "vp" || tok == "g" || tok == "o" || tok == "s" ||
               tok == "usemtl" || tok == "mtllib" || tok == "l") {
      continue;
    } else {
      fail_line(name, line_no, "unknown OBJ statement '" + std::string(tok) + "'");
    }
  }
  if (m.triangles.empty()) fail(name, "OBJ file has no faces");
  out.triangles_in_file = m.triangles.size();
  return out;
}

bool looks_ascii_stl(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.size() - i >= 5 && iequals(bytes.substr(i, 5), "solid");
}

}  // namespace

const char* to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::StlBinary: return "stl-binary";
    case MeshFormat::StlAscii: return "stl-ascii";
    case MeshFormat::Obj: return "obj";
  }
  return "?";
}

MeshFile parse_mesh(std::string_view bytes, const std::string& name, bool obj_hint) {
  if (bytes.empty()) fail(name, "the file is empty; an STL or OBJ mesh was expected");
  MeshFile out;
  if (obj_hint) {
    out = parse_obj(bytes, name);
  } else {
    // Binary first when the size matches the face count exactly: many exporters write binary
    // files whose 80-byte header begins with "solid".
    bool binary_size_ok = false;
    std::uint32_t n = 0;
    if (bytes.size() >= 84) {
      std::memcpy(&n, bytes.data() + 80, 4);
      binary_size_ok = 84 + 50ull * n == bytes.size();
    }
    if (binary_size_ok) {
      out = parse_stl_binary(bytes, name);
    } else if (looks_ascii_stl(bytes) && bytes.find('\0') == std::string_view::npos) {
      out = parse_stl_ascii(bytes, name);
    } else if (bytes.size() >= 84) {
      const std::uint64_t expected = 84 + 50ull * n;
      std::ostringstream os;
      os << "binary STL header says " << n << " facets, which needs " << expected << " bytes, but the file has "
         << bytes.size() << (bytes.size() < expected ? " (truncated)" : " (extra bytes)");
      if (bytes.size() >= 84 && (bytes.size() - 84) % 50 == 0) os << ", which would hold " << (bytes.size() - 84) / 50 << " facets";
      os
         << "; a binary or ASCII STL was expected";
      fail(name, os.str());
    } else {
      fail(name, "the file is " + std::to_string(bytes.size()) +
                     " bytes, too short for a binary STL and not ASCII STL; an STL or OBJ mesh was expected");
    }
  }
  if (out.mesh.triangles.empty()) fail(name, "the mesh has no triangles");
  out.degenerate_dropped = weld(out.mesh);
  if (out.mesh.triangles.empty()) fail(name, "every triangle of the mesh is degenerate");
  return out;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::error_code ec;  // opened, so it can be looked up; the error_code form all the same
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string() + ": is a folder; a file was expected");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string regular_file_problem(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return "";
  const bool absent = !ec || ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory;
  return absent ? "does not exist" : "cannot be looked up (" + ec.message() + ")";
}

MeshFile read_mesh(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".stl" && ext != ".obj")
    throw InputError(path.string() + ": unsupported mesh extension '" + ext + "'; .stl or .obj was expected");
  return parse_mesh(read_file(path), path.string(), ext == ".obj");
}

namespace {
bool g_writes_outputs = true;
}
bool writes_outputs() { return g_writes_outputs; }
void set_writes_outputs(bool on) { g_writes_outputs = on; }

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  if (!writes_outputs()) return;
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw RuntimeError(path.string() + ": cannot write (" + std::strerror(errno) + ")");
    const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() && std::fflush(f) == 0 &&
                    ::fsync(fileno(f)) == 0;
    const int err = errno;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
      std::filesystem::remove(tmp);
      throw RuntimeError(path.string() + ": write failed (" + std::strerror(err) + ")");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw RuntimeError(path.string() + ": cannot rename into place (" + ec.message() + ")");
  }
}

void write_stl(const std::filesystem::path& path, const TriMesh& mesh, const std::string& header) {
  std::string out(84 + 50 * mesh.triangles.size(), '\0');
  std::memcpy(out.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  // A binary header must not start with "solid" or naive readers take it for ASCII.
  if (out.compare(0, 5, "solid") == 0) out[0] = 'S';
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  std::memcpy(out.data() + 80, &n, 4);
  char* p = out.data() + 84;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] * units::kMToMm, b = mesh.vertices[t[1]] * units::kMToMm,
               c = mesh.vertices[t[2]] * units::kMToMm;
    Vec3 nrm = (b - a).cross(c - a);
    if (nrm.norm() > 0) nrm.normalize();
    const float f[12] = {float(nrm.x()), float(nrm.y()), float(nrm.z()), float(a.x()), float(a.y()), float(a.z()),
                         float(b.x()),   float(b.y()),   float(b.z()),   float(c.x()), float(c.y()), float(c.z())};
    std::memcpy(p, f, sizeof f);
    p += 50;
  }
  write_file_atomic(path, out);
}

}  // namespace ff
