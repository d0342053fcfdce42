// The volume readers against files written independently (volume_test_files.h):
// known headers, orientations and scalings, and every kind of bad file.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "volume/volume_readers.h"
#include "volume_test_files.h"

namespace deflect {
namespace {

using namespace deflect::test;

// A 3x4x5 int16 ramp: the value tells where a voxel sits, i fastest.
std::vector<std::int16_t> ramp() {
  std::vector<std::int16_t> v;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) v.push_back(static_cast<std::int16_t>(i + 10 * j + 100 * k));
  return v;
}

void expect_affine(const VolumeGrid& g, const double (&m)[3][4]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.index_to_world().linear(r, c), m[r][c], 1e-6) << r << "," << c;
    EXPECT_NEAR(g.index_to_world().offset[r], m[r][3], 1e-6) << r;
  }
}

// Expects a VolumeFileError whose message names the file and contains `what`.
template <typename Read>
void expect_refusal(const std::filesystem::path& file, const std::string& what, Read&& read) {
  try {
    read();
    ADD_FAILURE() << "read " << file << " without error, expected: " << what;
  } catch (const VolumeFileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}
void expect_nifti_refusal(const std::filesystem::path& file, const std::string& what) {
  expect_refusal(file, what, [&] { (void)read_volume_file(file, {}); });
}

TEST(NiftiReader, SformWinsOverQformAndSlopeInterceptApply) {
  NiftiFields f;
  f.slope = 2, f.intercept = -3;
  f.qform_code = 1, f.quatern[2] = 0.5;  // some other orientation, to be ignored
  f.sform_code = 2;
  const double srow[3][4] = {{0, -2, 0, 10}, {1.5, 0, 0, -20}, {0, 0.5, 3, 5}};
  std::memcpy(f.srow, srow, sizeof srow);
  const auto file = write_file("sform.nii", concat(nifti1_header(f), pack(ramp())));
  const VolumeGrid g = read_volume_file(file, {});
  EXPECT_EQ(g.size(), (GridSize{3, 4, 5}));
  expect_affine(g, srow);
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 2.0f * 432 - 3);
  EXPECT_FLOAT_EQ(g.at(1, 0, 2), 2.0f * 201 - 3);
  EXPECT_FLOAT_EQ(g.min_value(), -3.0f);
}

// niftilib reads a non-finite intercept as 0 and keeps the slope; a
// non-finite or zero slope means no scaling at all.
TEST(NiftiReader, NonFiniteInterceptKeepsTheSlope) {
  NiftiFields f;
  f.slope = 2, f.intercept = std::numeric_limits<float>::quiet_NaN();
  const VolumeGrid g = read_volume_file(write_file("nanint.nii", concat(nifti1_header(f), pack(ramp()))), {});
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 864.0f);
  EXPECT_FLOAT_EQ(g.at(1, 0, 0), 2.0f);
  f.slope = std::numeric_limits<float>::infinity(), f.intercept = 5;
  const VolumeGrid h = read_volume_file(write_file("infslope.nii", concat(nifti1_header(f), pack(ramp()))), {});
  EXPECT_FLOAT_EQ(h.at(2, 3, 4), 432.0f);
}

TEST(NiftiReader, QformQuaternionWithLeftHandedQfac) {
  NiftiFields f;
  f.qform_code = 1;
  // 90 degrees about z: (b, c, d) = (0, 0, sin 45), a = cos 45.
  f.quatern[2] = std::sin(std::numbers::pi / 4);
  f.qoffset[0] = 7, f.qoffset[1] = -8, f.qoffset[2] = 9;
  const double pix[8] = {-1, 2, 3, 4, 0, 0, 0, 0};  // qfac = -1 flips k
  std::memcpy(f.pixdim, pix, sizeof pix);
  const auto file = write_file("qform.nii", concat(nifti1_header(f), pack(ramp())));
  const VolumeGrid g = read_volume_file(file, {});
  // R = [[0,-1,0],[1,0,0],[0,0,1]], columns scaled by (2, 3, -4).
  const double expected[3][4] = {{0, -3, 0, 7}, {2, 0, 0, -8}, {0, 0, -4, 9}};
  expect_affine(g, expected);
}

TEST(NiftiReader, PixdimOnlyAndUnitsInMetres) {
  NiftiFields f;
  const double pix[8] = {1, 0.002, 0.003, 0.001, 0, 0, 0, 0};
  std::memcpy(f.pixdim, pix, sizeof pix);
  f.units = 1;  // metres: read as millimetres
  const auto file = write_file("pixdim.nii", concat(nifti1_header(f), pack(ramp())));
  const VolumeGrid g = read_volume_file(file, {});
  const double expected[3][4] = {{2, 0, 0, 0}, {0, 3, 0, 0}, {0, 0, 1, 0}};
  expect_affine(g, expected);
  EXPECT_NEAR(g.voxel_length(), std::cbrt(6.0), 1e-6);  // pixdim is a float
}

TEST(NiftiReader, BigEndianUint16AndGzip) {
  NiftiFields f;
  f.big_endian = true;
  f.datatype = 512, f.bitpix = 16;
  std::vector<std::uint16_t> data;
  for (std::int16_t v : ramp()) data.push_back(static_cast<std::uint16_t>(60000 - v));
  const Bytes bytes = concat(nifti1_header(f), pack(data, true));
  const auto gz = write_gzip("be.nii.gz", bytes);
  const VolumeGrid g = read_volume_file(gz, {});
  EXPECT_FLOAT_EQ(g.at(2, 1, 3), 60000.0f - 312);
  EXPECT_FLOAT_EQ(g.max_value(), 60000.0f);
}

TEST(NiftiReader, Nifti2Float32AndUint8) {
  NiftiFields f;
  f.datatype = 16, f.bitpix = 32;
  f.vox_offset = 544;
  f.sform_code = 1;
  const double srow[3][4] = {{0.5, 0, 0, -1}, {0, 0.5, 0, -2}, {0, 0, 0.5, -3}};
  std::memcpy(f.srow, srow, sizeof srow);
  std::vector<float> data;
  for (std::int16_t v : ramp()) data.push_back(0.25f * v);
  const VolumeGrid g = read_volume_file(write_file("two.nii", concat(nifti2_header(f), pack(data))), {});
  expect_affine(g, srow);
  EXPECT_FLOAT_EQ(g.at(1, 2, 3), 0.25f * 321);

  f.datatype = 2, f.bitpix = 8;
  std::vector<std::uint8_t> bytes;
  for (std::int16_t v : ramp()) bytes.push_back(static_cast<std::uint8_t>(v % 251));
  const VolumeGrid u = read_volume_file(write_gzip("two8.nii.gz", concat(nifti2_header(f), pack(bytes))), {});
  EXPECT_FLOAT_EQ(u.at(2, 3, 4), 432 % 251);
}

TEST(NiftiReader, RefusesBadFiles) {
  const Bytes good = concat(nifti1_header({}), pack(ramp()));
  Bytes cut(good.begin(), good.end() - 7);
  expect_nifti_refusal(write_file("cut.nii", cut), "truncated");
  expect_nifti_refusal(write_file("short.nii", Bytes(good.begin(), good.begin() + 200)), "truncated");
  const Bytes gz = read_file(write_gzip("whole.nii.gz", good));
  expect_nifti_refusal(write_file("cut.nii.gz", Bytes(gz.begin(), gz.begin() + static_cast<long>(gz.size() / 2))),
                       "truncated");
  // Cut within its first bytes: the header never inflates (it said "0 bytes, too short").
  expect_nifti_refusal(write_file("early.nii.gz", Bytes(gz.begin(), gz.begin() + 60)),
                       "bytes and stop, too few for a NIfTI header");
  // Cut just before the 8-byte trailer (CRC and length): every voxel inflates, but the stream has no end.
  expect_nifti_refusal(write_file("trailer.nii.gz", Bytes(gz.begin(), gz.end() - 8)), "truncated: the gzip data stops");
  expect_nifti_refusal(write_file("crc.nii.gz", Bytes(gz.begin(), gz.end() - 3)), "truncated: the gzip data stops");
  Bytes corrupt = gz;
  for (std::size_t k = 20; k < 40 && k < corrupt.size(); ++k) corrupt[k] ^= 0x5a;
  expect_nifti_refusal(write_file("corrupt.nii.gz", corrupt), "corrupt gzip data");
  expect_nifti_refusal(write_file("junk.nii", text(std::string(400, 'x'))), "not a NIfTI file");

  const auto with = [&](auto change, const char* name) {
    NiftiFields f;
    change(f);
    return write_file(name, concat(nifti1_header(f), pack(ramp())));
  };
  expect_nifti_refusal(with([](NiftiFields& f) { f.bitpix = 8; }, "bitpix.nii"), "bitpix is 8");
  expect_nifti_refusal(with([](NiftiFields& f) { f.datatype = 32, f.bitpix = 64; }, "complex.nii"),
                       "unsupported: datatype 32 (complex64)");
  expect_nifti_refusal(with([](NiftiFields& f) { f.datatype = 128, f.bitpix = 24; }, "rgb.nii"), "rgb24");
  expect_nifti_refusal(with([](NiftiFields& f) { f.datatype = 77; }, "unknown.nii"), "unknown NIfTI datatype 77");
  expect_nifti_refusal(with([](NiftiFields& f) { f.dim[0] = 4, f.dim[4] = 3; }, "frames.nii"), "3 volumes");
  expect_nifti_refusal(with([](NiftiFields& f) { f.dim[0] = 5, f.dim[4] = 1, f.dim[5] = 3; }, "vectors.nii"),
                       "3 values per voxel (dim[5], a vector or multi-component image)");
  expect_nifti_refusal(with([](NiftiFields& f) { f.dim[0] = 2; }, "flat.nii"), "not a volume");
  expect_nifti_refusal(with([](NiftiFields& f) { f.dim[2] = 0; }, "zero.nii"), "dim[2] = 0");
  expect_nifti_refusal(with([](NiftiFields& f) { f.pixdim[3] = 0; }, "pix0.nii"), "pixdim[3] = 0");
  expect_nifti_refusal(with([](NiftiFields& f) { f.sform_code = 1, f.srow[2][2] = 0; }, "singular.nii"),
                       "singular");
  NiftiFields low;
  low.vox_offset = 352;
  Bytes lowh = nifti1_header(low);
  put<float>(lowh, 108, 100.0f);
  expect_nifti_refusal(write_file("offset.nii", concat(lowh, pack(ramp()))), "vox_offset 100");
  Bytes pair = good;
  std::memcpy(pair.data() + 344, "ni1\0", 4);
  expect_nifti_refusal(write_file("pair.nii", pair), "separate .img file");
}

TEST(NiftiReader, RefusesTooLargeBeforeAllocating) {
  NiftiFields f;
  f.dim[1] = 30000, f.dim[2] = 30000, f.dim[3] = 30000;
  // Only a header: were the reader to allocate first, this would fail differently.
  const auto file = write_file("huge.nii", nifti1_header(f));
  expect_nifti_refusal(file, "max_memory_mb");
  NiftiFields g;
  g.vox_offset = 544;
  g.dim[1] = g.dim[2] = g.dim[3] = std::int64_t{1} << 40;  // NIfTI-2: products overflow 64 bits
  expect_nifti_refusal(write_file("huge2.nii", nifti2_header(g)), "more than any machine has");
  // A side too long to index, in a volume the memory budget would allow.
  NiftiFields thin;
  thin.vox_offset = 544;
  thin.dim[1] = std::int64_t{1} << 31, thin.dim[2] = thin.dim[3] = 2;
  VolumeReadOptions roomy;
  roomy.max_bytes = std::size_t{1} << 50;
  const auto long_side = write_file("long_side.nii", nifti2_header(thin));
  expect_refusal(long_side, "a side may have at most 2147483647 voxels",
                 [&] { (void)read_volume_file(long_side, roomy); });
  VolumeReadOptions small;
  small.max_bytes = 100;  // 3x4x5 float32 voxels need 240 bytes
  const auto ok = write_file("small.nii", concat(nifti1_header({}), pack(ramp())));
  expect_refusal(ok, "limit of", [&] { (void)read_volume_file(ok, small); });
}

std::string nrrd_header(const std::string& type, const std::string& encoding, const std::string& extra) {
  return "NRRD0004\n# written by the test\ntype: " + type + "\ndimension: 3\nsizes: 3 4 5\nencoding: " + encoding +
         "\n" + extra;
}

TEST(NrrdReader, AttachedRawInLpsSpaceBecomesRas) {
  const std::string h = nrrd_header("short", "raw",
                                    "endian: big\nspace: left-posterior-superior\n"
                                    "space directions: (0.5,0,0) (0,2,0) (0,0.25,1)\nspace origin: (10,20,30)\n"
                                    "kinds: domain domain domain\n\n");
  const VolumeGrid g = read_volume_file(write_file("lps.nrrd", concat(text(h), pack(ramp(), true))), {});
  const double expected[3][4] = {{-0.5, 0, 0, -10}, {0, -2, -0.25, -20}, {0, 0, 1, 30}};
  expect_affine(g, expected);
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 432);
}

TEST(NrrdReader, AttachedGzipAndDetachedHeaders) {
  std::vector<float> data;
  for (std::int16_t v : ramp()) data.push_back(v * 0.5f);
  const Bytes raw = pack(data);
  const std::string h = nrrd_header("float", "gzip", "endian: little\nspacings: 1 2 3\n\n");
  const Bytes gz = read_file(write_gzip("payload.gz", raw));
  const VolumeGrid a = read_volume_file(write_file("attached.nrrd", concat(text(h), gz)), {});
  const double spaced[3][4] = {{1, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 3, 0}};
  expect_affine(a, spaced);
  EXPECT_FLOAT_EQ(a.at(1, 1, 1), 55.5f);

  // Detached: raw data after a 16-byte preamble, and gzip data; no blank line needed.
  write_file("detached.raw", concat(Bytes(16, 7), raw));
  const VolumeGrid b = read_volume_file(
      write_file("raw.nhdr", text(nrrd_header("float", "raw", "endian: little\nbyte skip: 16\ndata file: detached.raw\n"))),
      {});
  EXPECT_FLOAT_EQ(b.at(2, 3, 4), 216.0f);
  write_gzip("detached.raw.gz", raw);
  const VolumeGrid c = read_volume_file(
      write_file("gz.nhdr", text(nrrd_header("float", "gzip", "endian: little\ndatafile: detached.raw.gz\n"))), {});
  EXPECT_FLOAT_EQ(c.at(2, 3, 4), 216.0f);
  // byte skip -1: the data are the file's last bytes.
  const VolumeGrid d = read_volume_file(
      write_file("tail.nhdr", text(nrrd_header("float", "raw", "endian: little\nbyte skip: -1\ndata file: detached.raw\n"))),
      {});
  EXPECT_FLOAT_EQ(d.at(0, 0, 1), 50.0f);
}

// Without space directions, "axis mins" place the grid and "axis maxs" give
// the spacing where "spacings" do not, with teem's centring rule: a cell-centred
// axis' min is its first cell's edge, half a spacing before the first sample,
// and it has `size` cells where a node-centred one has size - 1. The expected
// numbers are worked out by hand for sizes 3 4 5.
TEST(NrrdReader, AxisMinsAndMaxsPlaceGridsWithoutSpaceDirections) {
  const Bytes data = pack(ramp(), true);
  const auto read = [&](const std::string& name, const std::string& fields) {
    return read_volume_file(write_file(name, concat(text(nrrd_header("short", "raw", "endian: big\n" + fields + "\n")), data)),
                            {});
  };
  // Node x: at its min; cell y and unknown z (teem's default: cell): half a spacing in.
  const double spaced[3][4] = {{2, 0, 0, 10}, {0, 1, 0, -3.5}, {0, 0, 0.5, 1.25}};
  expect_affine(read("mins.nrrd", "spacings: 2 1 0.5\naxis mins: 10 -4 1\ncenters: node cell ???\n"), spaced);
  // No spacings: node axes span size - 1 spacings, cell axes size.
  const double spanned[3][4] = {{3, 0, 0, 0}, {0, 8.0 / 3, 0, 0}, {0, 0, 2, 1}};
  expect_affine(read("maxs.nrrd", "axis mins: 0 0 0\naxis maxs: 6 8 10\ncenterings: node node cell\n"), spanned);
  // NaN entries are missing ones.
  const double partial[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 5.5}, {0, 0, 1, 0}};
  expect_affine(read("nan.nrrd", "spacings: 1 1 1\naxis mins: nan 5 NaN\n"), partial);
  // Space directions make the per-axis fields descriptive, as in teem.
  const double directed[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  expect_affine(read("directed.nrrd", "space: RAS\nspace directions: (1,0,0) (0,1,0) (0,0,1)\naxis mins: 100 100 100\n"),
                directed);
  expect_refusal("badcenter.nrrd", "line 10: centers: \"middle\" is not cell, node or ???",
                 [&] { (void)read("badcenter.nrrd", "spacings: 1 1 1\naxis mins: 0 0 0\ncenters: cell middle node\n"); });
}

// World units are millimetres, as NIfTI's: "space units" (with space
// directions) or "units" (without) in metres or microns are converted; mixed
// units are refused.
TEST(NrrdReader, UnitsBecomeMillimetres) {
  const Bytes data = pack(ramp(), true);
  const auto read = [&](const std::string& name, const std::string& fields) {
    return read_volume_file(write_file(name, concat(text(nrrd_header("short", "raw", "endian: big\n" + fields + "\n")), data)),
                            {});
  };
  const double metres[3][4] = {{1000, 0, 0, 10}, {0, 2000, 0, 0}, {0, 0, 500, -20}};
  expect_affine(read("m.nrrd", "space: RAS\nspace directions: (1,0,0) (0,2,0) (0,0,0.5)\nspace origin: (0.01,0,-0.02)\n"
                               "space units: \"m\" \"m\" \"m\"\n"),
                metres);
  const double microns[3][4] = {{0.002, 0, 0, 0}, {0, 0.001, 0, 0}, {0, 0, 0.004, 0}};
  expect_affine(read("um.nrrd", "spacings: 2 1 4\nunits: um um um\n"), microns);
  // The micro sign and the Greek mu, as other writers spell microns (they were read as millimetres).
  expect_affine(read("micro.nrrd", "spacings: 2 1 4\nunits: \"\u00b5m\" \"\u00b5m\" \"\u00b5m\"\n"), microns);
  expect_affine(read("mu.nrrd", "spacings: 2 1 4\nunits: \"\u03bcm\" \"\u03bcm\" \"\u03bcm\"\n"), microns);
  const double as_is[3][4] = {{2, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 4, 0}};
  expect_affine(read("mm.nrrd", "spacings: 2 1 4\nunits: \"mm\" \"mm\" \"mm\"\n"), as_is);
  expect_refusal("mixed.nrrd", "line 9: units: \"mm\" \"m\" \"mm\" mixes units",
                 [&] { (void)read("mixed.nrrd", "spacings: 2 1 4\nunits: \"mm\" \"m\" \"mm\"\n"); });
}

// The NRRD format's type table lists these spellings too; "long long int" and
// "unsigned long long int" are the names teem itself writes for 64-bit data.
TEST(NrrdReader, LongLongTypeSpellings) {
  std::vector<std::int64_t> signed_data;
  std::vector<std::uint64_t> unsigned_data;
  for (std::int16_t v : ramp()) {
    signed_data.push_back(-3 * std::int64_t{v});
    unsigned_data.push_back(5 * std::uint64_t(v));
  }
  int n = 0;
  for (const char* name : {"long long int", "signed long long", "signed long long int"}) {
    const auto file = write_file("ll" + std::to_string(n++) + ".nrrd",
                                 concat(text(nrrd_header(name, "raw", "endian: big\n\n")), pack(signed_data, true)));
    const VolumeGrid g = read_volume_file(file, {});
    EXPECT_FLOAT_EQ(g.at(2, 3, 4), -1296.0f) << name;
    EXPECT_FLOAT_EQ(g.at(1, 0, 0), -3.0f) << name;
  }
  const std::string header = nrrd_header("unsigned long long int", "raw", "endian: little\n\n");
  const auto file = write_file("ull.nrrd", concat(text(header), pack(unsigned_data)));
  const VolumeGrid g = read_volume_file(file, {});
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 2160.0f);
  EXPECT_FLOAT_EQ(g.at(0, 1, 0), 50.0f);
}

// Teem reads the names of types, encodings and endians without regard to case.
TEST(NrrdReader, ValueNamesIgnoreCase) {
  const std::string h = nrrd_header("Short", "RAW", "Endian: Big\nspace: Left-Posterior-Superior\n\n");
  const VolumeGrid g = read_volume_file(write_file("cases.nrrd", concat(text(h), pack(ramp(), true))), {});
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 432);
  EXPECT_FLOAT_EQ(g.at(1, 2, 0), 21);
  EXPECT_NEAR(g.index_to_world().linear(0, 0), -1.0, 1e-12);
  const std::vector<float> data(60, 1.5f);
  write_gzip("cases.raw.gz", pack(data));
  const VolumeGrid z = read_volume_file(
      write_file("cases.nhdr", text(nrrd_header("FLOAT", "GZip", "endian: LITTLE\ndata file: cases.raw.gz\n"))), {});
  EXPECT_FLOAT_EQ(z.at(2, 3, 4), 1.5f);
}

// A detached header often ends without a newline after its last field.
TEST(NrrdReader, DetachedHeaderWithoutFinalNewline) {
  write_file("plain.raw", pack(ramp()));
  const VolumeGrid g = read_volume_file(
      write_file("nonl.nhdr", text(nrrd_header("short", "raw", "data file: plain.raw\nendian: little"))), {});
  EXPECT_EQ(g.size(), (GridSize{3, 4, 5}));
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 432);
  EXPECT_FLOAT_EQ(g.at(0, 2, 1), 120);
  // Line skip over a data file without newlines: refused, not read as one line.
  const auto no_newline = write_file("nonewline.raw", text(std::string(1 << 16, 'x')));
  const auto skip = write_file(
      "skip.nhdr", text(nrrd_header("short", "raw", "endian: little\nline skip: 1\ndata file: nonewline.raw\n")));
  expect_refusal(no_newline, "ends within the lines", [&] { (void)read_volume_file(skip, {}); });
  // A header that never ends is still refused.
  expect_nifti_refusal(write_file("long.nrrd", concat(text(nrrd_header("short", "raw", "endian: little\n")),
                                                      text(std::string(1 << 21, '#')))),
                       "first MiB");
}

// "data file" names several files only as "LIST" or a "%d" template; a single
// name may contain spaces.
TEST(NrrdReader, DataFileNameWithSpaces) {
  write_file("my scan.raw", pack(ramp(), true));
  const VolumeGrid g = read_volume_file(
      write_file("spaced.nhdr", text(nrrd_header("short", "raw", "endian: big\ndata file: my scan.raw\n"))), {});
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 432);
  EXPECT_FLOAT_EQ(g.at(1, 2, 0), 21);
  expect_nifti_refusal(write_file("list2.nhdr", text(nrrd_header("short", "raw", "endian: big\ndata file: LIST 2\n"))),
                       "several files");
  // A LIST's names follow on their own lines: the refusal comes before they are read as fields.
  expect_nifti_refusal(
      write_file("list.nhdr", text(nrrd_header("short", "raw", "endian: big\ndata file: LIST\nn_a.raw\nn_b.raw\n"))),
      "unsupported: data split over several files (data file: LIST)");
  // A field given twice is refused (the last copy used to win without a word).
  expect_nifti_refusal(write_file("twice.nhdr", text(nrrd_header("short", "raw", "endian: big\nspace origin: (1,1,1)\n"
                                                                               "space origin: (5,5,5)\ndata file: my scan.raw\n"))),
                       "the field \"space origin\" is given twice (first on line");
  expect_nifti_refusal(
      write_file("template.nhdr", text(nrrd_header("short", "raw", "endian: big\ndata file: slice%03d.raw 1 5 1\n"))),
      "several files");
}

TEST(NrrdReader, RefusesBadHeadersAndData) {
  const auto bad = [&](const std::string& name, const std::string& header, const Bytes& data, const std::string& what) {
    const auto file = write_file(name, concat(text(header), data));
    expect_nifti_refusal(file, what);
  };
  const Bytes data = pack(ramp());
  bad("bz.nrrd", nrrd_header("short", "bzip2", "endian: little\n\n"), data, "unsupported encoding \"bzip2\"");
  bad("block.nrrd", nrrd_header("block", "raw", "\n"), data, "unsupported type \"block\"");
  bad("noend.nrrd", nrrd_header("short", "raw", "\n"), data, "\"endian\"");
  bad("cut.nrrd", nrrd_header("short", "raw", "endian: little\n\n"), Bytes(data.begin(), data.end() - 2), "truncated");
  bad("sizes.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 4\nencoding: raw\nendian: little\n\n", data,
      "sizes: expected 3 values, got 2");
  bad("kinds.nrrd", nrrd_header("short", "raw", "endian: little\nkinds: domain domain\n\n"), data,
      "kinds: 2 entries for a 3-D volume");
  bad("dim4.nrrd", "NRRD0004\ntype: short\ndimension: 4\nsizes: 1 3 4 5\nencoding: raw\nendian: little\n\n", data,
      "dimension 4");
  bad("nosize.nrrd", "NRRD0004\ntype: short\ndimension: 3\nencoding: raw\nendian: little\n\n", data,
      "lacks the required field \"sizes\"");
  bad("dirs.nrrd", nrrd_header("short", "raw", "endian: little\nspace directions: (1,0,0) (0,1,0)\n\n"), data,
      "expected 3 vectors");
  bad("magic.nrrd", "NRRD9\n\n", data, "not a NRRD file");
  bad("nanorigin.nrrd", nrrd_header("short", "raw", "endian: little\nspace: RAS\nspace origin: (1,nan,3)\n\n"), data,
      "space origin: nan is not a position");
  bad("inforigin.nrrd", nrrd_header("short", "raw", "endian: little\nspace: RAS\nspace origin: (1,2,-inf)\n\n"), data,
      "space origin: -inf is not a position");
  bad("space.nrrd", nrrd_header("short", "raw", "endian: little\nspace: right-anterior-superior-time\n\n"), data,
      "unsupported space");
  bad("list.nhdr", nrrd_header("short", "raw", "endian: little\ndata file: LIST\n"), {}, "several files");
  const auto missing = write_file("missing.nhdr", text(nrrd_header("short", "raw", "endian: little\ndata file: nowhere.raw\n")));
  expect_nifti_refusal(missing, "nowhere.raw");
  // A colour or vector axis is not a third spatial one.
  bad("rgb.nrrd", nrrd_header("uchar", "raw", "kinds: RGB-color domain domain\n\n"), data,
      "line 7: kinds: axis 0 is \"RGB-color\", which is not spatial");
  bad("vector.nrrd", nrrd_header("uchar", "raw", "kinds: domain domain 3-vector\n\n"), data,
      "kinds: axis 2 is \"3-vector\"");
  // The data right after the fields, without the blank line: said so, not quoted.
  const Bytes binary = {0x00, 0x01, 0x02, 0xff, 0x0a, 0x05};
  bad("noblank.nrrd", nrrd_header("short", "raw", "endian: little\n"), binary,
      "line 8: binary data where a header field was expected (the blank line that ends the header is missing)");
  // Text data without the blank line: quoted, cut at 80 characters.
  bad("noblank_text.nrrd", nrrd_header("short", "raw", "endian: little\n"), text(std::string(500, 'A') + "\n"),
      "line 8: expected \"field: value\" (or the blank line before the data), got \"" + std::string(80, 'A') + "...\"");
  // Errors in a detached data file name the header as well as the data file.
  write_file("short.raw", Bytes(10, 1));
  const auto skipped = write_file(
      "skips.nhdr", text(nrrd_header("short", "raw", "endian: little\nline skip: 3\ndata file: short.raw\n")));
  expect_nifti_refusal(skipped, "its data file");
  expect_nifti_refusal(skipped, "short.raw: truncated: the data ends within the lines \"line skip\" skips");
  const auto gone = write_file(
      "gone.nhdr", text(nrrd_header("short", "raw", "endian: little\nline skip: 1\ndata file: gone.raw\n")));
  expect_nifti_refusal(gone, "its data file");
  expect_nifti_refusal(gone, "gone.raw: cannot open the file");
  // Data said to start past the file's end: how long the file is.
  const auto far = write_file("far.nhdr", text(nrrd_header("short", "raw", "endian: little\nbyte skip: 5000\ndata file: short.raw\n")));
  expect_nifti_refusal(far, "need 120 bytes from byte 5000, but the file is only 10 bytes long");
}

TEST(RawReader, DimensionsTypeSpacingOriginAndGzip) {
  RawVolumeSpec spec;
  spec.size = {3, 4, 5};
  spec.type = ScalarType::Int16;
  spec.spacing = {{0.5, 1, 2}};
  spec.origin = {{-1, -2, -3}};
  spec.header_bytes = 4;
  const Bytes bytes = concat(Bytes(4, 0), pack(ramp()));
  const VolumeGrid g = read_raw(write_file("v.raw", bytes), spec, {});
  const double expected[3][4] = {{0.5, 0, 0, -1}, {0, 1, 0, -2}, {0, 0, 2, -3}};
  expect_affine(g, expected);
  EXPECT_FLOAT_EQ(g.at(2, 3, 4), 432);
  EXPECT_FLOAT_EQ(read_raw(write_gzip("v.raw.gz", bytes), spec, {}).at(1, 2, 3), 321);

  const auto refuse = [&](const std::string& name, const Bytes& b, const std::string& what, bool gzip = false) {
    const auto file = gzip ? write_gzip(name, b) : write_file(name, b);
    expect_refusal(file, what, [&] { (void)read_raw(file, spec, {}); });
  };
  refuse("long.raw", concat(bytes, Bytes(10, 0)), "inconsistent");
  refuse("long.raw.gz", concat(bytes, Bytes(10, 0)), "inconsistent", true);
  refuse("short.raw", Bytes(bytes.begin(), bytes.end() - 1), "truncated");
  refuse("short.raw.gz", Bytes(bytes.begin(), bytes.end() - 1), "truncated", true);
  const auto none = scratch_dir() / "absent.raw";
  expect_refusal(none, "absent.raw: no such file", [&] { (void)read_raw(none, spec, {}); });
  expect_nifti_refusal(write_file("what.vol", bytes), "unsupported file type");
}

}  // namespace
}  // namespace deflect
