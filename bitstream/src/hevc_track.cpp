#include "hevc_track.h"

#include <cstring>
#include <vector>

#include "container_record.h"

extern "C" {
#include <libavcodec/avcodec.h>
}

namespace stereocast::bitstream_internal {

Status describe_base_view_track(AVCodecParameters* par, int width, int height,
                                std::span<const std::uint8_t> random_access_picture) {
  par->codec_type = AVMEDIA_TYPE_VIDEO;
  par->codec_id = AV_CODEC_ID_HEVC;
  par->width = width;
  par->height = height;
  par->format = AV_PIX_FMT_YUV420P;
  par->color_range = AVCOL_RANGE_MPEG;
  par->color_primaries = AVCOL_PRI_BT709;
  par->color_trc = AVCOL_TRC_BT709;
  par->color_space = AVCOL_SPC_BT709;
  std::vector<std::uint8_t> sets;
  if (const std::optional<AnnexB> split = split_annex_b(random_access_picture))
    for (const std::span<const std::uint8_t> nal : split->nals)
      if (const int type = (nal[0] >> 1) & 0x3F; type >= 32 && type <= 34) {
        sets.insert(sets.end(), {0, 0, 0, 1});
        sets.insert(sets.end(), nal.begin(), nal.end());
      }
  par->extradata =
      static_cast<std::uint8_t*>(av_mallocz(sets.size() + AV_INPUT_BUFFER_PADDING_SIZE));
  if (!par->extradata) return {ErrorCode::kLimitExceeded, "out of memory"};
  std::memcpy(par->extradata, sets.data(), sets.size());
  par->extradata_size = static_cast<int>(sets.size());
  return {};
}

}  // namespace stereocast::bitstream_internal
