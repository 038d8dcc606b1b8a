// STL/OBJ reading: valid files in every flavour read right; every malformed file is refused
// with an InputError naming the file (and line, for text), never a crash.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

#include "fingerforge/sdk/error.hpp"
#include "fingerforge/mesh_io.hpp"
#include "test_support.hpp"

using namespace ff;

namespace {

// A binary STL of the given triangles (mm), with a chosen header.
std::string binary_stl(const TriMesh& m, const std::string& header, long count_override = -1) {
  std::string out(84 + 50 * m.triangles.size(), '\0');
  std::memcpy(out.data(), header.data(), std::min<std::size_t>(80, header.size()));
  const std::uint32_t n = count_override >= 0 ? static_cast<std::uint32_t>(count_override) : static_cast<std::uint32_t>(m.triangles.size());
  std::memcpy(out.data() + 80, &n, 4);
  char* p = out.data() + 84;
  for (const auto& t : m.triangles) {
    float f[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) f[3 + 3 * k + a] = static_cast<float>(m.vertices[t[k]][a] * 1000);
    std::memcpy(p, f, 48);
    p += 50;
  }
  return out;
}

std::string ascii_stl(const TriMesh& m) {
  std::string s = "solid test\n";
  for (const auto& t : m.triangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3 v = m.vertices[t[k]] * 1000;
      s += "      vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid test\n";
}

TriMesh cube_10mm() { return make_box_mesh(Vec3(0.005, 0.005, 0.005)); }

void expect_refused(const std::string& bytes, const std::string& needle, const std::string& ext = ".stl") {
  test::TempDir dir;
  const auto file = dir / ("bad" + ext);
  test::write_text(file, bytes);
  try {
    read_mesh(file);
    FAIL() << "accepted a malformed file; expected an error containing '" << needle << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

}  // namespace

TEST(MeshIo, BinaryCubeReadsWithVolumeAndWelding) {
  const auto m = parse_mesh(binary_stl(cube_10mm(), "exported by test"), "cube.stl");
  EXPECT_EQ(m.format, MeshFormat::StlBinary);
  EXPECT_EQ(m.mesh.triangle_count(), 12u);
  EXPECT_EQ(m.mesh.vertices.size(), 8u);
  EXPECT_NEAR(signed_volume(m.mesh), 1e-6, 1e-12);
  EXPECT_TRUE(analyze_topology(m.mesh).closed());
}

TEST(MeshIo, BinaryWhoseHeaderStartsWithSolidIsStillBinary) {
  const auto m = parse_mesh(binary_stl(cube_10mm(), "solid cube exported by a CAD tool"), "trap.stl");
  EXPECT_EQ(m.format, MeshFormat::StlBinary);
  EXPECT_EQ(m.mesh.triangle_count(), 12u);
  EXPECT_NEAR(signed_volume(m.mesh), 1e-6, 1e-12);
}

TEST(MeshIo, AsciiCubeReads) {
  const auto m = parse_mesh(ascii_stl(cube_10mm()), "cube.stl");
  EXPECT_EQ(m.format, MeshFormat::StlAscii);
  EXPECT_EQ(m.mesh.triangle_count(), 12u);
  EXPECT_NEAR(signed_volume(m.mesh), 1e-6, 1e-12);
}

TEST(MeshIo, AsciiIsCaseInsensitiveAndToleratesCrlfAndExponents) {
  std::string s = ascii_stl(cube_10mm());
  std::string crlf;
  for (char c : s) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  for (auto& c : crlf) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const auto m = parse_mesh(crlf, "upper.stl");
  EXPECT_EQ(m.mesh.triangle_count(), 12u);
  const auto e = parse_mesh("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e1 0 0\nvertex 0 +1.0E1 0\nendloop\nendfacet\nendsolid x\n", "e.stl");
  EXPECT_NEAR(e.mesh.vertices[1].x(), 0.01, 1e-12);
}

TEST(MeshIo, ObjReadsWithPolygonsAndNegativeIndices) {
  const std::string obj =
      "# a unit-ish cube\nv 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nv 0 0 10\nv 10 0 10\nv 10 10 10\nv 0 10 10\n"
      "vn 0 0 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2/1 3/1 7/1 6/1\nf 3//1 4//1 8//1 7//1\nf -4 -1 -5 -8\n";
  test::TempDir dir;
  test::write_text(dir / "c.obj", obj);
  const auto m = read_mesh(dir / "c.obj");
  EXPECT_EQ(m.format, MeshFormat::Obj);
  EXPECT_EQ(m.mesh.triangle_count(), 12u);
  EXPECT_TRUE(analyze_topology(m.mesh).closed());
  EXPECT_NEAR(std::abs(signed_volume(m.mesh)), 1e-6, 1e-12);
}

TEST(MeshIo, WriteThenReadRoundTrips) {
  test::TempDir dir;
  write_stl(dir / "out.stl", cube_10mm(), "solid-looking header");
  const auto m = read_mesh(dir / "out.stl");
  EXPECT_EQ(m.format, MeshFormat::StlBinary);
  EXPECT_EQ(m.mesh.triangle_count(), 12u);
  EXPECT_NEAR(signed_volume(m.mesh), 1e-6, 1e-12);
}

TEST(MeshIo, EmptyFileRefused) { expect_refused("", "empty"); }
TEST(MeshIo, TinyGarbageRefused) { expect_refused("hello", "too short"); }
TEST(MeshIo, TruncatedBinaryRefused) {
  std::string b = binary_stl(cube_10mm(), "x");
  expect_refused(b.substr(0, b.size() - 30), "truncated");
}
TEST(MeshIo, CountDisagreeingWithSizeRefused) { expect_refused(binary_stl(cube_10mm(), "x", 11), "would hold 12 facets"); }
TEST(MeshIo, HugeCountRefused) { expect_refused(binary_stl(cube_10mm(), "x", 0xFFFFFFFF), "truncated"); }
TEST(MeshIo, BinaryNaNRefused) {
  TriMesh m = cube_10mm();
  m.vertices[3].x() = std::numeric_limits<double>::quiet_NaN();
  expect_refused(binary_stl(m, "x"), "NaN");
}
TEST(MeshIo, BinaryInfRefused) {
  TriMesh m = cube_10mm();
  m.vertices[2].z() = std::numeric_limits<double>::infinity();
  expect_refused(binary_stl(m, "x"), "infinite");
}
TEST(MeshIo, AsciiMissingEndsolidRefused) {
  std::string s = ascii_stl(cube_10mm());
  expect_refused(s.substr(0, s.rfind("endsolid")), "endsolid");
}
TEST(MeshIo, AsciiMissingEndfacetRefused) {
  expect_refused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nfacet normal 0 0 1\n", ":8:");
}
TEST(MeshIo, AsciiFourVerticesRefused) {
  expect_refused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid a\n",
                 "4 vertices");
}
TEST(MeshIo, AsciiTwoVerticesRefused) {
  expect_refused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid a\n", "2 vertices");
}
TEST(MeshIo, AsciiBadNumberRefusedWithLine) {
  expect_refused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0x 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n",
                 ":5:");
}
TEST(MeshIo, AsciiNanRefused) {
  expect_refused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n",
                 "NaN");
}
TEST(MeshIo, AsciiWithNulBytesRefused) {
  std::string s = "solid a\n";
  s += std::string(100, '\0');
  expect_refused(s, "STL");
}
TEST(MeshIo, AllDegenerateRefused) {
  expect_refused("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n",
                 "degenerate");
}
TEST(MeshIo, ObjBadIndexRefused) { expect_refused("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", ":4:", ".obj"); }
TEST(MeshIo, ObjUnknownStatementRefused) { expect_refused("v 0 0 0\nbogus 1 2\n", ":2:", ".obj"); }
TEST(MeshIo, ObjWithoutFacesRefused) { expect_refused("v 0 0 0\n", "no faces", ".obj"); }
TEST(MeshIo, UnknownExtensionRefused) { expect_refused("solid", "extension", ".ply"); }
TEST(MeshIo, MissingFileRefused) {
  EXPECT_THROW(read_mesh("/nonexistent/fingerforge/x.stl"), InputError);
}

namespace {
std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
// What a failed write may leave in a folder: nothing but the files that were there before.
std::vector<std::string> entries(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}
TriMesh many_triangles() {
  TriMesh m;
  for (int i = 0; i < 200; ++i) append(m, make_box_mesh(Vec3(0.001, 0.001, 0.001), Pose(Eigen::Translation3d(0.003 * i, 0, 0))));
  return m;
}
}  // namespace

// An output is either complete or absent; an older file of that name survives a failed write.
// The write fails part-way (the file-size limit below what the STL needs: the "disk full" case)
// and at the rename (the target is a folder); a folder that does not exist is not created.
TEST(MeshIo, AtomicWriteLeavesTheOldFileAndNoPartOnFailure) {
  test::TempDir dir;
  test::write_text(dir / "x.stl", "old content");
  const TriMesh big = many_triangles();  // 2400 triangles: 120 kB
  {
    struct rlimit before {};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
    struct rlimit small = before;
    small.rlim_cur = 4096;
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // a failing write(), not a signal
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    bool threw = false;
    try {
      write_stl(dir / "x.stl", big);
    } catch (const RuntimeError& e) {
      threw = true;
      EXPECT_NE(std::string(e.what()).find("x.stl"), std::string::npos) << e.what();
    }
    setrlimit(RLIMIT_FSIZE, &before);
    std::signal(SIGXFSZ, old_handler);
    EXPECT_TRUE(threw) << "a write past the file-size limit reported success";
  }
  EXPECT_EQ(read_all(dir / "x.stl"), "old content");
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"x.stl"}));

  std::filesystem::create_directories(dir / "y.stl" / "inside");
  EXPECT_THROW(write_stl(dir / "y.stl", big), RuntimeError);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "y.stl" / "inside"));
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"x.stl", "y.stl"}));

  EXPECT_THROW(write_stl(dir / "missing" / "x.stl", big), RuntimeError);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));

  write_stl(dir / "x.stl", big);  // and when it works, the new file replaces the old one whole
  EXPECT_EQ(read_all(dir / "x.stl").size(), 84 + 50 * big.triangles.size());
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"x.stl", "y.stl"}));
}

TEST(MeshIo, RandomBytesNeverCrash) {
  // Not a proof, a tripwire: random garbage of many sizes is either parsed or refused cleanly.
  std::uint64_t x = 88172645463325252ULL;
  for (int round = 0; round < 300; ++round) {
    std::string bytes(static_cast<std::size_t>(round * 7 % 700), '\0');
    for (char& c : bytes) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      c = static_cast<char>(x & 0xff);
    }
    if (round % 3 == 0) bytes = "solid " + bytes;
    try {
      parse_mesh(bytes, "random.stl", round % 5 == 0);
    } catch (const InputError&) {
    }
  }
}
