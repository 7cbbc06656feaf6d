// PLY reading: every encoding, any element/property layout, and every
// rejection rule of read_ply.h.
#include "kinema/offline/read_ply.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "kinema/runtime/error.h"
#include "test_assets.h"

namespace {

using kinema::parse_ply;

// Appends v's bytes, most significant first when big_endian.
template <class T>
void put(std::string& bytes, T v, bool big_endian) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  const bool host_little = first == 1;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    bytes.push_back(static_cast<char>(raw[host_little == big_endian ? sizeof(T) - 1 - i : i]));
}

// The message of the kinema::Error that parse_ply throws on bytes, or "".
std::string error_of(const std::string& bytes) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  try {
    parse_ply("mesh.ply", bytes, V, F);
  } catch (const kinema::Error& e) {
    return e.what();
  }
  return "";
}

const char* kAsciiTriangle =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST(ReadPly, ReadsAsciiTriangle) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", kAsciiTriangle, V, F);
  ASSERT_EQ(V.rows(), 3);
  ASSERT_EQ(F.rows(), 1);
  EXPECT_EQ(V.row(1), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(V.row(2), Eigen::RowVector3d(0, 1, 0));
  EXPECT_EQ(F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(ReadPly, ReadsCrlfHeaderAndComments) {
  const std::string bytes =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info none\r\nelement vertex 3\r\n"
      "property double x\r\nproperty double y\r\nproperty double z\r\nelement face 1\r\n"
      "property list uchar uint vertex_index\r\nend_header\r\n0 0 0\r\n2 0 0\r\n0 2 0\r\n3 2 1 0\r\n";
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", bytes, V, F);
  EXPECT_EQ(V.row(2), Eigen::RowVector3d(0, 2, 0));
  EXPECT_EQ(F.row(0), Eigen::RowVector3i(2, 1, 0));
}

std::string binary_mesh(bool big_endian) {
  std::string bytes = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const double xyz[9] = {0.5, -1.25, 3, 1e-3, 2, 0, 7, 8, 9};
  for (double v : xyz) put(bytes, v, big_endian);
  put<std::uint8_t>(bytes, 3, big_endian);
  for (int i : {2, 0, 1}) put<std::int32_t>(bytes, i, big_endian);
  return bytes;
}

TEST(ReadPly, ReadsBinaryLittleEndian) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", binary_mesh(false), V, F);
  EXPECT_EQ(V.row(0), Eigen::RowVector3d(0.5, -1.25, 3));
  EXPECT_EQ(V.row(1), Eigen::RowVector3d(1e-3, 2, 0));
  EXPECT_EQ(F.row(0), Eigen::RowVector3i(2, 0, 1));
}

TEST(ReadPly, ReadsBinaryBigEndian) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", binary_mesh(true), V, F);
  EXPECT_EQ(V.row(0), Eigen::RowVector3d(0.5, -1.25, 3));
  EXPECT_EQ(V.row(2), Eigen::RowVector3d(7, 8, 9));
  EXPECT_EQ(F.row(0), Eigen::RowVector3i(2, 0, 1));
}

TEST(ReadPly, SkipsOtherElementsAndPropertiesIncludingLists) {
  // A leading element, vertex properties out of order with a list among them,
  // and a face element with a scalar before its index list.
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\n"
      "element material 2\nproperty uchar red\nproperty list ushort float data\n"
      "element vertex 3\nproperty float z\nproperty short nx\nproperty float x\n"
      "property list uint8 int16 texture\nproperty double y\n"
      "element face 1\nproperty int8 flags\nproperty list uint16 uint32 vertex_indices\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  put<std::uint8_t>(bytes, 255, false);
  put<std::uint16_t>(bytes, 2, false);
  put<float>(bytes, 1.f, false);
  put<float>(bytes, 2.f, false);
  put<std::uint8_t>(bytes, 0, false);
  put<std::uint16_t>(bytes, 0, false);
  for (int v = 0; v < 3; ++v) {
    put<float>(bytes, 10.f + v, false);      // z
    put<std::int16_t>(bytes, 7, false);      // nx
    put<float>(bytes, float(v), false);      // x
    put<std::uint8_t>(bytes, 2, false);      // texture list of 2
    put<std::int16_t>(bytes, -1, false);
    put<std::int16_t>(bytes, -2, false);
    put<double>(bytes, 20.0 + v, false);     // y
  }
  put<std::int8_t>(bytes, -5, false);
  put<std::uint16_t>(bytes, 3, false);
  for (std::uint32_t i : {0u, 1u, 2u}) put(bytes, i, false);
  put<std::int32_t>(bytes, 0, false);
  put<std::int32_t>(bytes, 1, false);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", bytes, V, F);
  EXPECT_EQ(V.row(0), Eigen::RowVector3d(0, 20, 10));
  EXPECT_EQ(V.row(2), Eigen::RowVector3d(2, 22, 12));
  ASSERT_EQ(F.rows(), 1);
  EXPECT_EQ(F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(ReadPly, ReadsCoordinatesOfAnyNumericType) {
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty char x\nproperty ushort y\n"
      "property float32 z\nend_header\n";
  put<std::int8_t>(bytes, -7, true);
  put<std::uint16_t>(bytes, 60000, true);
  put<float>(bytes, 0.25f, true);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", bytes, V, F);
  EXPECT_EQ(V.row(0), Eigen::RowVector3d(-7, 60000, 0.25));
  EXPECT_EQ(F.rows(), 0);
}

TEST(ReadPly, FanTriangulatesPolygons) {
  const std::string bytes =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 2 0\n5 0 1 2 3 4\n";
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  parse_ply("mesh.ply", bytes, V, F);
  ASSERT_EQ(F.rows(), 3);
  EXPECT_EQ(F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(F.row(2), Eigen::RowVector3i(0, 3, 4));
}

TEST(ReadPly, RejectsAFileNotStartingWithPly) {
  EXPECT_NE(error_of("plx\nformat ascii 1.0\nend_header\n").find("mesh.ply: header line 1: not a PLY file"),
            std::string::npos);
}

TEST(ReadPly, RejectsAMissingFormatLine) {
  EXPECT_NE(error_of("ply\nelement vertex 0\nend_header\n").find("header line 2: expected the format line"),
            std::string::npos);
}

TEST(ReadPly, RejectsAnUnknownFormat) {
  EXPECT_NE(error_of("ply\nformat binary_middle_endian 1.0\nend_header\n").find("header line 2: unknown format"),
            std::string::npos);
}

TEST(ReadPly, RejectsATruncatedHeader) {
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nprop")
                .find("header line 5: the header ends without an end_header line"),
            std::string::npos);
}

TEST(ReadPly, RejectsAnUnknownPropertyType) {
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n")
                .find("header line 4: unknown type \"quad\""),
            std::string::npos);
}

TEST(ReadPly, RejectsAVertexCountTheDataCannotHold) {
  // 1000 double vertices need 24000 bytes; the file has 48.
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n";
  for (int i = 0; i < 6; ++i) put<double>(bytes, 0.0, false);
  EXPECT_NE(error_of(bytes).find("header line 3: element vertex claims 1000 rows, more than the 48 bytes"),
            std::string::npos);
}

TEST(ReadPly, RejectsAnAsciiVertexCountTheDataCannotHold) {
  const std::string bytes =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n0 0 0\n1 1 1\n";
  EXPECT_NE(error_of(bytes).find("header line 3: element vertex claims 4 rows"), std::string::npos);
}

TEST(ReadPly, RejectsCountsAboveOneBillion) {
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 2000000000\nend_header\n")
                .find("header line 3: element count 2000000000 is more than the limit of 1e9"),
            std::string::npos);
}

TEST(ReadPly, RejectsTruncatedData) {
  // The header's size check passes (a face takes at least 1 byte), the data stops inside face 1.
  std::string bytes = binary_mesh(false);
  bytes.replace(bytes.find("element face 1"), 14, "element face 2");
  put<std::uint8_t>(bytes, 3, false);
  put<std::int32_t>(bytes, 0, false);
  EXPECT_NE(error_of(bytes).find("mesh.ply: face 1: list of 3 values runs past the end"), std::string::npos);
}

TEST(ReadPly, RejectsDataEndingInsideAVertex) {
  const std::string bytes =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n0 0 0 1        \n";  // room for 2 vertices, values for 4/3
  EXPECT_NE(error_of(bytes).find("vertex 1: the data ends here"), std::string::npos);
}

TEST(ReadPly, RejectsFaceIndicesOutOfRange) {
  std::string text = kAsciiTriangle;
  text.replace(text.find("3 0 1 2"), 7, "3 0 1 3");
  EXPECT_NE(error_of(text).find("face 0: vertex index 3 out of range [0, 3)"), std::string::npos);
}

TEST(ReadPly, RejectsNegativeFaceIndices) {
  std::string text = kAsciiTriangle;
  text.replace(text.find("3 0 1 2"), 7, "3 0 -1 2");
  EXPECT_NE(error_of(text).find("face 0: vertex index -1 out of range"), std::string::npos);
}

TEST(ReadPly, RejectsFacesWithFewerThanThreeVertices) {
  std::string text = kAsciiTriangle;
  text.replace(text.find("3 0 1 2"), 7, "2 0 1");
  EXPECT_NE(error_of(text).find("face 0: has 2 vertices; a face needs at least 3"), std::string::npos);
}

TEST(ReadPly, RejectsNaNCoordinates) {
  std::string text = kAsciiTriangle;
  text.replace(text.find("1 0 0\n"), 6, "1 nan 0\n");
  EXPECT_NE(error_of(text).find("vertex 1: y is not a finite number"), std::string::npos);
}

TEST(ReadPly, RejectsInfiniteBinaryCoordinates) {
  std::string bytes = binary_mesh(false);
  const double infinity = std::numeric_limits<double>::infinity();
  std::memcpy(&bytes[bytes.find("end_header\n") + 11 + 8 * 5], &infinity, 8);
  EXPECT_NE(error_of(bytes).find("vertex 1: z is not a finite number"), std::string::npos);
}

TEST(ReadPly, RejectsNonNumericAsciiTokens) {
  std::string text = kAsciiTriangle;
  text.replace(text.find("0 1 0\n"), 6, "0 1 zero\n");
  EXPECT_NE(error_of(text).find("vertex 2: \"zero\" is not a number"), std::string::npos);
}

TEST(ReadPly, RejectsAMeshWithoutVertexCoordinates) {
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n")
                .find("header line 3: the vertex element has no property z"),
            std::string::npos);
}

TEST(ReadPly, RejectsAMissingFile) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  const std::string path = kinema_test::scratch_dir("read_ply_missing") + "/absent.ply";
  try {
    kinema::read_ply(path, V, F);
    FAIL() << "no error";
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ReadPly, ReadsTheRobotArmMesh) {
  REQUIRE_SHARED_ASSET(path, "course/robot-arm.ply");
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  kinema::read_ply(path, V, F);
  EXPECT_EQ(V.rows(), 4646);
  EXPECT_EQ(F.rows(), 9268);
  EXPECT_GE(F.minCoeff(), 0);
  EXPECT_LT(F.maxCoeff(), 4646);
}

}  // namespace
