// ReadMesh (OFF, PLY ascii and binary), WriteOff and WritePly.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/mesh.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ErrorOf;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

void ExpectRefused(const std::string& path, const std::string& word) {
  const std::string message = ErrorOf([&] { ReadMesh(path); });
  EXPECT_TRUE(Has(message, path));
  EXPECT_TRUE(Has(message, word));
}

// A square pyramid with coordinates that need all 17 digits.
PolygonMesh Pyramid() {
  PolygonMesh mesh;
  mesh.vertices = {{0.1, 0.2, 1.0 / 3.0},
                   {1e-17, -2.5, 7.0},
                   {123456.789, 0.3, -0.0},
                   {1.0, 1.0 / 7.0, 2.0},
                   {0.5, 0.5, 1e300}};
  mesh.faces = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return mesh;
}

void ExpectSameMesh(const PolygonMesh& a, const PolygonMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i], b.vertices[i]) << "vertex " << i;
  }
  EXPECT_EQ(a.faces, b.faces);
}

TEST(IoMeshTest, OffRoundTripIsExact) {
  TempDir dir;
  WriteOff(dir / "p.off", Pyramid());
  EXPECT_EQ(ReadText(dir / "p.off"), MeshToOffText(Pyramid()));
  ExpectSameMesh(ReadMesh(dir / "p.off"), Pyramid());
}

TEST(IoMeshTest, PlyAsciiRoundTripIsExact) {
  TempDir dir;
  WritePly(dir / "p.ply", Pyramid());
  EXPECT_TRUE(Has(ReadText(dir / "p.ply"), "format ascii 1.0"));
  ExpectSameMesh(ReadMesh(dir / "p.ply"), Pyramid());
}

TEST(IoMeshTest, OffVariantsCommentsAndColours) {
  TempDir dir;
  WriteText(dir / "c.off",
            "# leading comment\nCOFF\n4 2\n"
            "0 0 0 255 0 0 255\n1 0 0 0 255 0 255 # comment\n"
            "0 1 0 0 0 255 255\n\n1 1 0 9 9 9 9\n"
            "3 0 1 2 1.0 0.0 0.0\n3  2 1 3\n");
  PolygonMesh mesh = ReadMesh(dir / "c.off");
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh.vertices[3], Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(mesh.faces, std::vector<std::vector<int>>({{0, 1, 2}, {2, 1, 3}}));
  WriteText(dir / "n.off",
            "NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n"
            "0 1 0 0 0 1\n3 0 1 2\n");
  mesh = ReadMesh(dir / "n.off");
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(0, 1, 0));
  // Plain OFF: free layout across lines.
  WriteText(dir / "plain.off", "OFF\n3 1 3\n0 0\n0 1 0 0 0 1 0\n3 0 1 2");
  mesh = ReadMesh(dir / "plain.off");
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh.faces.size(), 1u);
}

TEST(IoMeshTest, BadOffIsRefused) {
  TempDir dir;
  const std::string full = MeshToOffText(Pyramid());
  WriteText(dir / "cut.off", full.substr(0, full.size() - 8));
  ExpectRefused(dir / "cut.off", "truncated");
  WriteText(dir / "cut2.off", full.substr(0, 40));
  ExpectRefused(dir / "cut2.off", "truncated");
  WriteText(dir / "absurd.off", "OFF\n1000000000 1 0\n0 0 0\n");
  ExpectRefused(dir / "absurd.off", "absurd");
  WriteText(dir / "big.off", "OFF\n1000000 1000000 0\n0 0 0\n");
  ExpectRefused(dir / "big.off", "cannot fit");
  WriteText(dir / "range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  ExpectRefused(dir / "range.off", "out of range");
  WriteText(dir / "neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  ExpectRefused(dir / "neg.off", "out of range");
  WriteText(dir / "two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  ExpectRefused(dir / "two.off", "at least 3");
  WriteText(dir / "nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  ExpectRefused(dir / "nan.off", "non-finite");
  WriteText(dir / "word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n");
  ExpectRefused(dir / "word.off", "number");
  WriteText(dir / "4d.off", "4OFF\n1 0 0\n0 0 0 0\n");
  ExpectRefused(dir / "4d.off", "magic");
  WriteText(dir / "junk.off", "solid ascii\n");
  ExpectRefused(dir / "junk.off", "magic");
  WriteText(dir / "empty.off", "");
  ExpectRefused(dir / "empty.off", "empty");
  ExpectRefused(dir / "missing.off", "not found");
  PolygonMesh bad = Pyramid();
  bad.faces[0][1] = 5;
  EXPECT_THROW(WriteOff(dir / "bad.off", bad), std::invalid_argument);
}

// Binary PLY bytes, written by hand.
class Bytes {
 public:
  explicit Bytes(bool big) : big_(big) {}
  Bytes& Text(const std::string& s) {
    data_ += s;
    return *this;
  }
  template <typename T>
  Bytes& Put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_) std::reverse(raw, raw + sizeof(T));  // the host is little
    data_.append(raw, sizeof(T));
    return *this;
  }
  const std::string& str() const { return data_; }

 private:
  bool big_;
  std::string data_;
};

// Little endian: float x y z with a colour between, a face with uchar/int
// list and a flags property, then an element with a list to skip.
std::string LittlePly() {
  Bytes b(false);
  b.Text(
      "ply\nformat binary_little_endian 1.0\ncomment hand made\n"
      "element vertex 4\nproperty float x\nproperty uchar red\n"
      "property float y\nproperty float z\nproperty double confidence\n"
      "element face 2\nproperty list uchar int vertex_indices\n"
      "property short flags\n"
      "element edge 1\nproperty list ushort uint loop\nproperty int tag\n"
      "end_header\n");
  const float xyz[4][3] = {{0, 0, 0}, {1.5f, 0, 0}, {0, 2.25f, 0}, {1, 1, -3}};
  for (const auto& p : xyz) {
    b.Put(p[0]).Put(uint8_t{200}).Put(p[1]).Put(p[2]).Put(0.5);
  }
  b.Put(uint8_t{3}).Put(int32_t{0}).Put(int32_t{1}).Put(int32_t{2});
  b.Put(int16_t{-1});
  b.Put(uint8_t{4}).Put(int32_t{3}).Put(int32_t{2}).Put(int32_t{1});
  b.Put(int32_t{0}).Put(int16_t{7});
  b.Put(uint16_t{2}).Put(uint32_t{9}).Put(uint32_t{8}).Put(int32_t{5});
  return b.str();
}

TEST(IoMeshTest, BinaryLittleEndianPly) {
  TempDir dir;
  WriteText(dir / "l.ply", LittlePly());
  const PolygonMesh mesh = ReadMesh(dir / "l.ply");
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1.5, 0, 0));
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(0, 2.25, 0));
  EXPECT_EQ(mesh.vertices[3], Eigen::Vector3d(1, 1, -3));
  EXPECT_EQ(mesh.faces,
            std::vector<std::vector<int>>({{0, 1, 2}, {3, 2, 1, 0}}));
}

TEST(IoMeshTest, BinaryBigEndianPlyWithDoublesAndVertexIndex) {
  TempDir dir;
  Bytes b(true);
  b.Text(
      "ply\r\nformat binary_big_endian 1.0\r\nelement material 1\r\n"
      "property uchar kind\r\nelement vertex 3\r\nproperty double z\r\n"
      "property double y\r\nproperty double x\r\nelement face 1\r\n"
      "property int flags\r\nproperty list int uint vertex_index\r\n"
      "end_header\r\n");
  b.Put(uint8_t{1});
  b.Put(0.1).Put(0.2).Put(0.3);
  b.Put(1.0 / 3.0).Put(0.0).Put(-1e-300);
  b.Put(5.0).Put(6.0).Put(7.0);
  b.Put(int32_t{-9})
      .Put(int32_t{3})
      .Put(uint32_t{2})
      .Put(uint32_t{0})
      .Put(uint32_t{1});
  WriteText(dir / "b.ply", b.str());
  const PolygonMesh mesh = ReadMesh(dir / "b.ply");
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[0], Eigen::Vector3d(0.3, 0.2, 0.1));
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(-1e-300, 0.0, 1.0 / 3.0));
  EXPECT_EQ(mesh.faces, std::vector<std::vector<int>>({{2, 0, 1}}));
}

TEST(IoMeshTest, BadPlyIsRefused) {
  TempDir dir;
  const std::string good = LittlePly();
  WriteText(dir / "cut.ply", good.substr(0, good.size() - 3));
  ExpectRefused(dir / "cut.ply", "truncated");
  WriteText(dir / "cut_header.ply", good.substr(0, 60));
  ExpectRefused(dir / "cut_header.ply", "end_header");
  std::string absurd = good;
  absurd.replace(absurd.find("vertex 4"), 8, "vertex 400000000");
  WriteText(dir / "absurd.ply", absurd);
  ExpectRefused(dir / "absurd.ply", "absurd");
  std::string big = good;
  big.replace(big.find("vertex 4"), 8, "vertex 4000000");
  WriteText(dir / "big.ply", big);
  ExpectRefused(dir / "big.ply", "cannot fit");

  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  WriteText(dir / "range.ply", head + "3 0 1 3\n");
  ExpectRefused(dir / "range.ply", "out of range");
  WriteText(dir / "two.ply", head + "2 0 1\n");
  ExpectRefused(dir / "two.ply", "at least 3");
  WriteText(dir / "frac.ply", head + "3 0 1.5 2\n");
  ExpectRefused(dir / "frac.ply", "fraction");
  WriteText(dir / "short.ply", head + "3 0 1\n");
  ExpectRefused(dir / "short.ply", "truncated");
  WriteText(dir / "huge_list.ply", head + "255 0 1\n");
  ExpectRefused(dir / "huge_list.ply", "list");
  std::string nan = head;
  nan.replace(nan.find("1 0 0\n"), 6, "1 inf 0\n");
  WriteText(dir / "inf.ply", nan + "3 0 1 2\n");
  ExpectRefused(dir / "inf.ply", "non-finite");
  WriteText(dir / "ok.ply", head + "3 0 1 2\n");
  EXPECT_EQ(ReadMesh(dir / "ok.ply").faces.size(), 1u);

  WriteText(dir / "format.ply",
            "ply\nformat binary_middle_endian 1.0\n"
            "end_header\n");
  ExpectRefused(dir / "format.ply", "format");
  WriteText(dir / "noxyz.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\n"
            "property float x\nend_header\n1\n");
  ExpectRefused(dir / "noxyz.ply", "x, y or z");
  WriteText(dir / "type.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\n"
            "property quad x\nend_header\n1\n");
  ExpectRefused(dir / "type.ply", "type");
  WriteText(dir / "plyx.ply", "plyx\nformat ascii 1.0\nend_header\n");
  ExpectRefused(dir / "plyx.ply", "magic");
}

TEST(IoMeshTest, SharedGroundTruthMeshesRead) {
  RANGEBREP_REQUIRE_SHARED(scenes, "scenes");
  const PolygonMesh mesh = ReadMesh(scenes + "/box_clean.gt.off");
  EXPECT_GE(mesh.vertices.size(), 8u);
  EXPECT_GE(mesh.faces.size(), 6u);
}

}  // namespace
}  // namespace rangebrep
