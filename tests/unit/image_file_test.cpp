// PGM and PNG readers and the PNG writer, on files the test writes (good, truncated, 16-bit, oversize, ...).
#include <gtest/gtest.h>
#include <png.h>
#include <sys/stat.h>

#include <cstdio>
#include <string>
#include <vector>

#include "io/image_file.hpp"
#include "temp_dir.hpp"

namespace arreg::io {
namespace {

using test::TempDir;

std::string pgm(int w, int h, int maxval, const std::string& pixels, const std::string& comment = "") {
  return "P5\n" + comment + std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n" + pixels;
}

std::string ramp(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s.push_back(char(uint8_t(i * 7)));
  return s;
}

/// Writes a PNG with libpng directly, so the reader is tested against files it did not write.
void writeTestPng(const std::string& path, int w, int h, int depth, int colour, const std::vector<uint8_t>& data,
                  const std::vector<png_color>& palette = {}, const std::vector<png_byte>& trns = {}) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_EQ(setjmp(png_jmpbuf(png)), 0);
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, depth, colour, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), int(palette.size()));
  if (!trns.empty()) png_set_tRNS(png, info, trns.data(), int(trns.size()), nullptr);
  png_write_info(png, info);
  const std::size_t rowBytes = data.size() / std::size_t(h);
  for (int y = 0; y < h; ++y) png_write_row(png, data.data() + std::size_t(y) * rowBytes);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

class ImageFileTest : public ::testing::Test {
 protected:
  TempDir dir;
  ErrorText msg;
  static GreyFrame frame;  // 1.3 MB: static, as in the program
};
GreyFrame ImageFileTest::frame;

TEST_F(ImageFileTest, ReadsPgmWithComments) {
  const std::string pixels = ramp(12);
  const std::string p = dir.write("a.pgm", pgm(4, 3, 255, pixels, "# a comment\n# another\n"));
  ASSERT_TRUE(readGreyImage(p.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.width(), 4);
  EXPECT_EQ(frame.height(), 3);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(frame.view().at(i % 4, i / 4), uint8_t(pixels[i])) << i;
}

TEST_F(ImageFileTest, PgmCommentBetweenAnyTokensAndSmallMaxvalRescaled) {
  const std::string p = dir.write("b.pgm", std::string("P5#c\n2#x\n 1\n#m\n15\n") + char(0) + char(15));
  ASSERT_TRUE(readGreyImage(p.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 0);
  EXPECT_EQ(frame.view().at(1, 0), 255);
}

TEST_F(ImageFileTest, TruncatedPgmNamesFileOffsetAndCounts) {
  const std::string header = "P5\n640 480\n255\n";  // 15 bytes
  const std::string p = dir.write("frame.pgm", header + std::string(1000, 'x'));
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kTruncated);
  EXPECT_EQ(std::string(msg.c_str()), p + ": truncated pixel data at byte 1015: expected 307200 bytes, got 1000");
  EXPECT_STREQ(imageErrorName(s.error()), "truncated");
}

TEST_F(ImageFileTest, TruncatedPgmHeader) {
  const std::string p = dir.write("h.pgm", "P5\n640 ");
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kTruncated);
  EXPECT_NE(std::string(msg.c_str()).find("at byte 7"), std::string::npos) << msg.c_str();
}

TEST_F(ImageFileTest, SixteenBitPgmRejected) {
  const std::string p = dir.write("deep.pgm", pgm(2, 2, 65535, std::string(8, '\0')));
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kUnsupportedDepth);
  EXPECT_NE(std::string(msg.c_str()).find("16-bit"), std::string::npos) << msg.c_str();
  EXPECT_EQ(std::string(msg.c_str()).rfind(p, 0), 0u) << "message starts with the path";
}

TEST_F(ImageFileTest, MalformedPgmHeaders) {
  for (const std::string& bytes : {std::string("P5\nabc 3\n255\n"), std::string("P5\n0 3\n255\n"),
                                   std::string("P5\n2 2\n0\n"), std::string("P5\n2 2\n255x")}) {
    const std::string p = dir.write("m.pgm", bytes + std::string(8, '\0'));
    const auto s = readGreyImage(p.c_str(), frame, msg);
    ASSERT_FALSE(s.isOk()) << bytes;
    EXPECT_EQ(s.error(), ImageError::kMalformed) << bytes << " -> " << msg.c_str();
  }
}

TEST_F(ImageFileTest, OversizePgmRejectedBeforeReading) {
  const std::string p = dir.write("big.pgm", pgm(limits::kMaxFrameWidth + 1, 10, 255, ""));
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kTooLarge);
  EXPECT_NE(std::string(msg.c_str()).find("1281x10 exceeds the maximum frame size 1280x1024"), std::string::npos)
      << msg.c_str();
}

TEST_F(ImageFileTest, WrongMagicEmptyMissingDirectoryFifo) {
  struct Case {
    std::string path;
    ImageError want;
  };
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const Case cases[] = {
      {dir.write("x.pgm", "GIF89a..."), ImageError::kUnknownFormat},
      {dir.write("p2.pgm", "P2\n1 1\n255\n0\n"), ImageError::kUnsupported},
      {dir.write("empty.pgm", ""), ImageError::kEmpty},
      {dir.file("missing.pgm"), ImageError::kOpenFailed},
      {dir.path(), ImageError::kNotRegularFile},
      {fifo, ImageError::kNotRegularFile},  // must not block waiting for a writer
  };
  for (const Case& c : cases) {
    const auto s = readGreyImage(c.path.c_str(), frame, msg);
    ASSERT_FALSE(s.isOk()) << c.path;
    EXPECT_EQ(s.error(), c.want) << c.path << ": " << msg.c_str();
    EXPECT_EQ(std::string(msg.c_str()).rfind(c.path + ": ", 0), 0u) << msg.c_str();
  }
}

TEST_F(ImageFileTest, ReadsGreyPng) {
  std::vector<uint8_t> px(5 * 3);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(i * 17);
  const std::string p = dir.file("g.png");
  writeTestPng(p, 5, 3, 8, PNG_COLOR_TYPE_GRAY, px);
  ASSERT_TRUE(readGreyImage(p.c_str(), frame, msg).isOk()) << msg.c_str();
  ASSERT_EQ(frame.width(), 5);
  ASSERT_EQ(frame.height(), 3);
  for (std::size_t i = 0; i < px.size(); ++i) EXPECT_EQ(frame.view().at(int(i % 5), int(i / 5)), px[i]);
}

TEST_F(ImageFileTest, RgbAndRgbaPngConvertedWithIntegerLuma) {
  // (R, G, B) -> (77 R + 150 G + 29 B + 128) >> 8
  const std::vector<uint8_t> rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 200, 30};
  const std::string p = dir.file("c.png");
  writeTestPng(p, 4, 1, 8, PNG_COLOR_TYPE_RGB, rgb);
  ASSERT_TRUE(readGreyImage(p.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 77);   // (19635 + 128) >> 8 = 77
  EXPECT_EQ(frame.view().at(1, 0), 149);  // (38250 + 128) >> 8 = 149
  EXPECT_EQ(frame.view().at(2, 0), 29);   // (7395 + 128) >> 8 = 29
  EXPECT_EQ(frame.view().at(3, 0), 124);  // (770 + 30000 + 870 + 128) >> 8 = 124

  const std::vector<uint8_t> rgba = {255, 0, 0, 7, 0, 0, 255, 200};
  const std::string q = dir.file("ca.png");
  writeTestPng(q, 2, 1, 8, PNG_COLOR_TYPE_RGB_ALPHA, rgba);
  ASSERT_TRUE(readGreyImage(q.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 77);
  EXPECT_EQ(frame.view().at(1, 0), 29);
}

TEST_F(ImageFileTest, PaletteAndGreyAlphaPng) {
  const std::vector<png_color> pal = {{0, 0, 0}, {255, 255, 255}, {255, 0, 0}};
  const std::string p = dir.file("pal.png");
  writeTestPng(p, 3, 1, 8, PNG_COLOR_TYPE_PALETTE, {2, 1, 0}, pal);
  ASSERT_TRUE(readGreyImage(p.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 77);
  EXPECT_EQ(frame.view().at(1, 0), 255);
  EXPECT_EQ(frame.view().at(2, 0), 0);

  // A palette with transparency (tRNS) expands to RGBA inside libpng; the alpha is dropped.
  const std::string t = dir.file("paltrns.png");
  writeTestPng(t, 3, 1, 8, PNG_COLOR_TYPE_PALETTE, {2, 1, 0}, pal, {0, 128, 255});
  ASSERT_TRUE(readGreyImage(t.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 77);
  EXPECT_EQ(frame.view().at(1, 0), 255);

  const std::string q = dir.file("ga.png");
  writeTestPng(q, 2, 1, 8, PNG_COLOR_TYPE_GRAY_ALPHA, {90, 0, 180, 255});
  ASSERT_TRUE(readGreyImage(q.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 90);
  EXPECT_EQ(frame.view().at(1, 0), 180);
}

TEST_F(ImageFileTest, SixteenBitPngRejected) {
  const std::string p = dir.file("deep.png");
  writeTestPng(p, 2, 2, 16, PNG_COLOR_TYPE_GRAY, std::vector<uint8_t>(8, 0x80));
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kUnsupportedDepth);
  EXPECT_EQ(std::string(msg.c_str()), p + ": 16-bit PNG is not supported; 8-bit expected");
}

TEST_F(ImageFileTest, OversizePngRejected) {
  const std::string p = dir.file("big.png");
  writeTestPng(p, 8, limits::kMaxFrameHeight + 1, 8, PNG_COLOR_TYPE_GRAY,
               std::vector<uint8_t>(std::size_t(8) * (limits::kMaxFrameHeight + 1), 0));
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kTooLarge);
}

TEST_F(ImageFileTest, TruncatedAndCorruptPngDoNotCrash) {
  std::vector<uint8_t> px(64 * 64);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = uint8_t((i * 2654435761u) >> 13);  // poorly compressible
  const std::string good = dir.file("good.png");
  writeTestPng(good, 64, 64, 8, PNG_COLOR_TYPE_GRAY, px);
  const std::string bytes = test::readFile(good);
  ASSERT_GT(bytes.size(), 200u);
  // Every truncation point inside the file: an error, never a crash (libpng longjmp path).
  for (std::size_t cut = 8; cut + 12 < bytes.size(); cut += 97) {
    const std::string p = dir.write("cut.png", bytes.substr(0, cut));
    const auto s = readGreyImage(p.c_str(), frame, msg);
    ASSERT_FALSE(s.isOk()) << cut;
    EXPECT_TRUE(s.error() == ImageError::kTruncated || s.error() == ImageError::kDecodeFailed) << msg.c_str();
  }
  const std::string p = dir.write("cut.png", bytes.substr(0, bytes.size() / 2));
  const auto s = readGreyImage(p.c_str(), frame, msg);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), ImageError::kTruncated);
  EXPECT_NE(std::string(msg.c_str()).find(": truncated PNG at byte "), std::string::npos) << msg.c_str();

  std::string corrupt = bytes;
  corrupt[40] = char(corrupt[40] ^ 0x55);  // inside IDAT: CRC or zlib error
  const std::string c = dir.write("corrupt.png", corrupt);
  const auto sc = readGreyImage(c.c_str(), frame, msg);
  ASSERT_FALSE(sc.isOk());
  EXPECT_EQ(sc.error(), ImageError::kDecodeFailed) << msg.c_str();
}

TEST_F(ImageFileTest, PngWriterRoundTripsGreyAndRgb) {
  std::vector<uint8_t> px(7 * 5);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(255 - i * 5);
  const std::string p = dir.file("w.png");
  ASSERT_TRUE(writeGreyPng(p.c_str(), ConstGreyView{px.data(), 7, 5, 7}, msg).isOk()) << msg.c_str();
  ASSERT_TRUE(readGreyImage(p.c_str(), frame, msg).isOk()) << msg.c_str();
  ASSERT_EQ(frame.width(), 7);
  for (std::size_t i = 0; i < px.size(); ++i) EXPECT_EQ(frame.view().at(int(i % 7), int(i / 7)), px[i]);

  const std::vector<uint8_t> rgb = {255, 0, 0, 0, 0, 255};
  const std::string q = dir.file("rgb.png");
  ASSERT_TRUE(writeRgbPng(q.c_str(), rgb.data(), 2, 1, 6, msg).isOk()) << msg.c_str();
  ASSERT_TRUE(readGreyImage(q.c_str(), frame, msg).isOk()) << msg.c_str();
  EXPECT_EQ(frame.view().at(0, 0), 77);
  EXPECT_EQ(frame.view().at(1, 0), 29);

  const auto bad = writeGreyPng(dir.file("no/such/dir.png").c_str(), ConstGreyView{px.data(), 7, 5, 7}, msg);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.error(), ImageError::kWriteFailed);
}

}  // namespace
}  // namespace arreg::io
