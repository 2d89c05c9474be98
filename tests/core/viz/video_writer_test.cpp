#include "core/viz/video_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

extern "C" {
#include <libavformat/avformat.h>
}

namespace restock {
namespace {

// What a player sees in the file: its video stream's codec, size, packets and duration.
struct Probe {
  AVCodecID codec = AV_CODEC_ID_NONE;
  int width = 0, height = 0, packets = 0;
  double duration_s = 0;
};

Probe ProbeFile(const std::string& path) {
  Probe p;
  AVFormatContext* f = nullptr;
  if (avformat_open_input(&f, path.c_str(), nullptr, nullptr) < 0) return p;
  avformat_find_stream_info(f, nullptr);
  const int s = av_find_best_stream(f, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s >= 0) {
    p.codec = f->streams[s]->codecpar->codec_id;
    p.width = f->streams[s]->codecpar->width;
    p.height = f->streams[s]->codecpar->height;
    p.duration_s = f->duration / double(AV_TIME_BASE);
    AVPacket* pkt = av_packet_alloc();
    while (av_read_frame(f, pkt) >= 0) {
      p.packets += pkt->stream_index == s;
      av_packet_unref(pkt);
    }
    av_packet_free(&pkt);
  }
  avformat_close_input(&f);
  return p;
}

// 25 frames at 10 fps: an H.264 MP4 of 2.5 s with every frame in it.
TEST(VideoWriterTest, WritesEveryFrameAtItsRate) {
  const std::string path = ::testing::TempDir() + "/video_writer_test.mp4";
  auto w = VideoWriter::Open(path, 64, 48, 10);
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (int k = 0; k < 25; ++k) {
    Image frame(64, 48, {uint8_t(10 * k), 80, uint8_t(250 - 10 * k)});
    for (int u = 0; u < 64; ++u) frame.Set(u, (2 * k) % 48, {255, 255, 255});  // a moving line
    ASSERT_TRUE(w.value()->Add(frame).ok());
  }
  ASSERT_TRUE(w.value()->Close().ok());
  EXPECT_EQ(w.value()->frames(), 25);
  const Probe p = ProbeFile(path);
  EXPECT_EQ(p.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(p.width, 64);
  EXPECT_EQ(p.height, 48);
  EXPECT_EQ(p.packets, 25);
  EXPECT_NEAR(p.duration_s, 2.5, 0.1 + 1e-9);  // one frame period of container rounding
  EXPECT_FALSE(w.value()->Add(Image(64, 48)).ok());  // closed
}

TEST(VideoWriterTest, BadSizesAreNamed) {
  const std::string path = ::testing::TempDir() + "/video_writer_bad.mp4";
  auto odd = VideoWriter::Open(path, 63, 48, 10);
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("63x48"), std::string::npos) << odd.error().message;
  auto w = VideoWriter::Open(path, 64, 48, 10);
  ASSERT_TRUE(w.ok());
  const Status s = w.value()->Add(Image(32, 24));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("32x24"), std::string::npos);
  EXPECT_FALSE(VideoWriter::Open("/nonexistent/dir/v.mp4", 64, 48, 10).ok());
}

}  // namespace
}  // namespace restock
