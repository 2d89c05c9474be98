#include "core/viz/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace restock {
namespace {

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof(text));
  return text;
}

}  // namespace

struct VideoWriter::Codec {
  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  bool open = false;
  ~Codec() {
    sws_freeContext(scale);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&encoder);
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
  }
  // Sends `f` (null: flush) and writes every packet the encoder has ready.
  int Encode(AVFrame* f) {
    int rc = avcodec_send_frame(encoder, f);
    while (rc >= 0) {
      rc = avcodec_receive_packet(encoder, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return 0;
      if (rc < 0) return rc;
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);
    }
    return rc;
  }
};

Expected<std::unique_ptr<VideoWriter>> VideoWriter::Open(const std::string& path, int width, int height, int fps) {
  auto fail = [&](const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "video '" + path + "': " + what); };
  if (width <= 0 || height <= 0 || width % 2 || height % 2 || fps <= 0)
    return fail(std::to_string(width) + "x" + std::to_string(height) + " at " + std::to_string(fps) +
                " fps: sizes must be positive and even, the rate positive");
  std::unique_ptr<VideoWriter> w(new VideoWriter());
  w->codec_ = std::make_unique<Codec>();
  w->path_ = path;
  w->width_ = width;
  w->height_ = height;
  Codec& c = *w->codec_;
  if (avformat_alloc_output_context2(&c.format, nullptr, "mp4", path.c_str()) < 0 || !c.format) return fail("no MP4 muxer");
  // H.264 where libavcodec has it (Debian's links x264), MPEG-4 part 2 otherwise.
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (!codec) return fail("libavcodec has neither an H.264 nor an MPEG-4 encoder");
  c.stream = avformat_new_stream(c.format, nullptr);
  c.encoder = avcodec_alloc_context3(codec);
  c.frame = av_frame_alloc();
  c.packet = av_packet_alloc();
  if (!c.stream || !c.encoder || !c.frame || !c.packet) return fail("out of memory");
  c.encoder->width = width;
  c.encoder->height = height;
  c.encoder->time_base = AVRational{1, fps};
  c.encoder->framerate = AVRational{fps, 1};
  c.encoder->pix_fmt = AV_PIX_FMT_YUV420P;
  c.encoder->gop_size = 2 * fps;
  c.encoder->thread_count = 1;  // the run's threads are for perception
  if (c.format->oformat->flags & AVFMT_GLOBALHEADER) c.encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (codec->id == AV_CODEC_ID_H264) av_opt_set(c.encoder->priv_data, "preset", "veryfast", 0);
  if (int rc = avcodec_open2(c.encoder, codec, nullptr); rc < 0) return fail("cannot open the encoder: " + AvError(rc));
  if (int rc = avcodec_parameters_from_context(c.stream->codecpar, c.encoder); rc < 0) return fail(AvError(rc));
  c.stream->time_base = c.encoder->time_base;
  if (int rc = avio_open(&c.format->pb, path.c_str(), AVIO_FLAG_WRITE); rc < 0) return fail("cannot write: " + AvError(rc));
  if (int rc = avformat_write_header(c.format, nullptr); rc < 0) return fail("cannot write the header: " + AvError(rc));
  c.frame->format = AV_PIX_FMT_YUV420P;
  c.frame->width = width;
  c.frame->height = height;
  if (int rc = av_frame_get_buffer(c.frame, 0); rc < 0) return fail(AvError(rc));
  c.scale = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr,
                           nullptr, nullptr);
  if (!c.scale) return fail("no RGB to YUV conversion");
  c.open = true;
  return w;
}

VideoWriter::~VideoWriter() { (void)Close(); }

Status VideoWriter::Add(const Image& image) {
  if (!codec_ || !codec_->open) return MakeError(ErrorCode::kInvalidArgument, "video '" + path_ + "' is closed");
  if (image.width != width_ || image.height != height_)
    return MakeError(ErrorCode::kInvalidArgument, "video '" + path_ + "': a " + std::to_string(image.width) + "x" +
                                                      std::to_string(image.height) + " frame in a " +
                                                      std::to_string(width_) + "x" + std::to_string(height_) + " video");
  Codec& c = *codec_;
  if (int rc = av_frame_make_writable(c.frame); rc < 0) return MakeError(ErrorCode::kInternal, AvError(rc));
  const uint8_t* src[1] = {image.rgb.data()};
  const int stride[1] = {3 * width_};
  sws_scale(c.scale, src, stride, 0, height_, c.frame->data, c.frame->linesize);
  c.frame->pts = frames_++;
  if (int rc = c.Encode(c.frame); rc < 0)
    return MakeError(ErrorCode::kInternal, "video '" + path_ + "': encoding: " + AvError(rc));
  return Status::Ok();
}

Status VideoWriter::Close() {
  if (!codec_ || !codec_->open) return Status::Ok();
  Codec& c = *codec_;
  c.open = false;
  const int flushed = c.Encode(nullptr);
  const int trailer = av_write_trailer(c.format);
  if (flushed < 0 || trailer < 0)
    return MakeError(ErrorCode::kInternal, "video '" + path_ + "': finishing: " + AvError(flushed < 0 ? flushed : trailer));
  return Status::Ok();
}

}  // namespace restock
