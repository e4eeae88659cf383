// spec/containers.md §2–4 without a container library: the NAL framing rebuilds any Annex B
// buffer exactly, the stereocast SEI survives emulation prevention, records round-trip, and a
// lost picture leaves the stream's offsets in place.
#include <gtest/gtest.h>

#include <random>

#include "container_record.h"
#include "stereocast/container.h"

namespace stereocast::bitstream_internal {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(NalFraming, RebuildsStartCodesOfEveryLengthAndTrailingZeros) {
  const Bytes data{0, 0, 0, 1, 0x40, 1, 7, 0, 0, 1, 0x42, 1, 9, 0, 0, 0, 0, 0, 1, 0x26, 1, 3, 0, 0};
  const std::optional<AnnexB> split = split_annex_b(data);
  ASSERT_TRUE(split);
  ASSERT_EQ(split->nals.size(), 3u);
  EXPECT_EQ(split->framing.zeros_before, (Bytes{3, 2, 5}));
  EXPECT_EQ(split->framing.zeros_after, 2);
  EXPECT_EQ(join_annex_b(split->nals, split->framing), data);
}

TEST(NalFraming, RefusesWhatIsNotAnnexB) {
  EXPECT_FALSE(split_annex_b(Bytes{1, 2, 3}));
  EXPECT_FALSE(split_annex_b(Bytes{0, 1, 5}));                   // one zero is no start code
  EXPECT_FALSE(split_annex_b(Bytes{0, 0, 1}));                   // an empty NAL unit
  EXPECT_FALSE(split_length_prefixed(Bytes{0, 0, 0, 9, 1}, 4));  // a length past the end
}

TEST(StereocastSei, CarriesAnyPayloadThroughEmulationPrevention) {
  std::mt19937 random(5);
  for (const std::size_t size : {0u, 1u, 254u, 255u, 300u, 70000u}) {
    Bytes payload(size);
    for (std::uint8_t& b : payload) b = static_cast<std::uint8_t>(random() % 4);  // many 00 00 0x
    const Bytes nal = stereocast_sei_nal(payload);
    for (std::size_t i = 2; i + 2 < nal.size(); ++i)
      ASSERT_FALSE(nal[i] == 0 && nal[i + 1] == 0 && nal[i + 2] <= 2) << "at " << i;
    const std::optional<Bytes> back = stereocast_sei_payload(nal);
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, payload);
  }
  EXPECT_FALSE(stereocast_sei_payload(Bytes{0x4E, 1, 5, 16, 0, 0}));  // a prefix SEI, too short
}

TEST(UnitRecord, RoundTripsAndRestoresTheUnit) {
  const Bytes picture{0, 0, 0, 1, 0x26, 1, 0xAB, 0, 0, 1, 0x02, 1, 0xCD};
  Bytes unit{9, 9, 9};
  unit.insert(unit.end(), picture.begin(), picture.end());
  unit.insert(unit.end(), {8, 8});
  UnitRecord r;
  r.elided = true;
  r.random_access = true;
  r.index = 42;
  r.sent_us = 123456789;
  r.elided_offset = 3;
  r.elided_length = static_cast<std::uint32_t>(picture.size());
  r.framing = split_annex_b(picture)->framing;
  r.bytes = {9, 9, 9, 8, 8};
  Result<UnitRecord> back = read_unit_record(write_unit_record(r), false);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->index, 42u);
  EXPECT_EQ(back->sent_us, 123456789u);
  EXPECT_TRUE(back->random_access);
  EXPECT_EQ(restore_unit(*back, std::span<const std::uint8_t>(picture)), unit);
  // A lost picture: zeros in its place, the length kept (the reader then finds the CRC wrong).
  const Bytes lost = restore_unit(*back, std::nullopt);
  ASSERT_EQ(lost.size(), unit.size());
  EXPECT_EQ(lost[3], 0);
  EXPECT_EQ(lost.back(), 8);
}

TEST(UnitRecord, RefusesWhatIsNotOne) {
  UnitRecord r;
  r.bytes = {1, 2, 3};
  Bytes bytes = write_unit_record(r);
  bytes[4] = 2;  // another version
  EXPECT_FALSE(read_unit_record(bytes, false).ok());
  EXPECT_FALSE(read_unit_record(Bytes{'S', 'C', 'S', 'T', 1, 0}, false).ok());  // cut short
}

TEST(Sniffing, TellsCarriersByTheirFirstBytes) {
  EXPECT_EQ(sniff_container(Bytes{0x8A, 'S', 'C', 'A', 'S', 'T', 0x0D, 0x0A}), Container::kScast);
  EXPECT_EQ(sniff_container(Bytes{0x1A, 0x45, 0xDF, 0xA3, 0, 0}), Container::kMatroska);
  EXPECT_EQ(sniff_container(Bytes{0, 0, 0, 0x20, 'f', 't', 'y', 'p'}), Container::kMp4);
  Bytes ts(376, 0xFF);
  ts[0] = ts[188] = 0x47;
  EXPECT_EQ(sniff_container(ts), Container::kMpegTs);
  ts[188] = 0;
  EXPECT_FALSE(sniff_container(ts));
  EXPECT_FALSE(sniff_container(Bytes{0x47, 0, 0}));  // less than a packet
  EXPECT_TRUE(is_url("udp://127.0.0.1:5000"));
  EXPECT_FALSE(is_url("out/a.ts"));
}

}  // namespace
}  // namespace stereocast::bitstream_internal
