// The decoding process of spec §10.1: the decoded-size budget, stream starts in mid-stream,
// ancillary chunks, timestamps, profiles, repeated stream headers, the JPEG marker structure
// and the one meaning of `truncated`.
#include <gtest/gtest.h>

#include <cstring>

#include "../support/stream_units.h"
#include "conformance_scene.h"
#include "stereocast/bitstream.h"
#include "stream_surgery.h"

namespace stereocast {
namespace {

using conformance::EditableChunk;
using conformance::EditableStream;
using conformance::make_unit;

using ::stereocast::testing::write_units;

std::vector<AccessUnit> units_of(int n, int w, int h, int views = 1) {
  std::vector<AccessUnit> out;
  for (int i = 0; i < n; ++i) out.push_back(make_unit(w, h, views, i, 3000 * i));
  return out;
}

struct Read {
  std::vector<DecodedUnit> units;
  std::vector<StreamError> errors;
  std::optional<StreamHeader> header;
};

// The whole input through the incremental reader, in pieces of `piece` bytes.
Read read_all(std::span<const std::uint8_t> bytes, const ReadLimits& limits = {},
              std::size_t piece = SIZE_MAX) {
  StreamReader reader(limits);
  Read out;
  for (std::size_t at = 0; at < bytes.size(); at += piece) {
    reader.push(bytes.subspan(at, std::min(piece, bytes.size() - at)));
    while (auto u = reader.next()) out.units.push_back(std::move(*u));
  }
  reader.close();
  while (auto u = reader.next()) out.units.push_back(std::move(*u));
  out.errors = reader.errors();
  out.header = reader.header();
  return out;
}

std::vector<std::uint64_t> indices(const Read& r) {
  std::vector<std::uint64_t> out;
  for (const DecodedUnit& u : r.units) out.push_back(u.unit.index);
  return out;
}

std::vector<std::uint8_t> cat(std::vector<std::uint8_t> a, const std::vector<std::uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(BitstreamBudget, AValidStreamOfOneHugeViewIsRefusedAtItsView) {
  // 16384x16384 is within every side limit, but 2^28 samples: 2.9 GB decoded, from 42 KB.
  const auto bytes = conformance::uniform_stream(16384, 16384, 1);
  EXPECT_LT(bytes.size(), 50'000u);
  const Read r = read_all(bytes);
  EXPECT_TRUE(r.units.empty());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kDecodedSizeExceeded);
  EXPECT_EQ(r.errors[0].offset,
            EditableStream::split(bytes).offset_of(EditableStream::split(bytes).find("VIEW")));
  // Sixteen of them (693 KB, ~47 GB decoded) are refused at the first view the same way.
  const Read sixteen = read_all(conformance::uniform_stream(16384, 16384, 16));
  ASSERT_EQ(sixteen.errors.size(), 1u);
  EXPECT_EQ(sixteen.errors[0].id, StreamErrorId::kDecodedSizeExceeded);
}

TEST(BitstreamBudget, CountsEveryViewOfTheUnit) {
  // Two 8192x8192 views: each is the whole budget (2^26), the two exceed it at the second.
  const auto bytes = conformance::uniform_stream(8192, 8192, 2);
  const EditableStream s = EditableStream::split(bytes);
  const Read r = read_all(bytes);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kDecodedSizeExceeded);
  EXPECT_EQ(r.errors[0].offset, s.offset_of(s.find("VIEW", 1)));
}

TEST(BitstreamBudget, AUnitExactlyAtTheBudgetDecodes) {
  const auto bytes = conformance::uniform_stream(300, 200, 2);
  ReadLimits limits;
  limits.max_unit_samples = 2 * 300 * 200;
  const Read r = read_all(bytes, limits);
  ASSERT_TRUE(r.errors.empty());
  ASSERT_EQ(r.units.size(), 1u);
  const ReferenceView& v = r.units[0].unit.views[1];
  EXPECT_EQ(v.texture.at(299, 199, 2), 0);
  EXPECT_EQ(v.delta.at(299, 199), 1.0f);
  limits.max_unit_samples -= 1;
  const Read over = read_all(bytes, limits);
  ASSERT_EQ(over.errors.size(), 1u);
  EXPECT_EQ(over.errors[0].id, StreamErrorId::kDecodedSizeExceeded);
}

TEST(BitstreamStreamStarts, ConcatenatedStreamsDecodeOneAfterTheOther) {
  StreamOptions other;
  other.time_base = {1, 30};
  const auto a = write_units(units_of(3, 32, 24));
  const auto b = write_units(units_of(2, 20, 10, 2), other);  // another header, ts from 0 again
  for (std::size_t piece : {SIZE_MAX, std::size_t{7}}) {
    const Read r = read_all(cat(a, b), {}, piece);
    EXPECT_TRUE(r.errors.empty()) << stream_error_name(r.errors.at(0).id);
    ASSERT_EQ(indices(r), (std::vector<std::uint64_t>{0, 1, 2, 0, 1}));
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(r.units[i].info.stream, i < 3 ? 0u : 1u);
    ASSERT_TRUE(r.header);
    EXPECT_EQ(r.header->time_base.denominator, 30u);  // the second stream's is in force
  }
}

TEST(BitstreamStreamStarts, ASignatureAfterDamageStartsTheNextStream) {
  const auto a = write_units(units_of(3, 32, 24));
  const auto b = write_units(units_of(2, 32, 24));
  auto cut = a;
  cut.resize(a.size() - 100);  // inside unit 2: its body now runs into b
  const Read r = read_all(cat(cut, b));
  EXPECT_EQ(indices(r), (std::vector<std::uint64_t>{0, 1, 0, 1}));
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.units[3].info.stream, 1u);
}

TEST(BitstreamStreamStarts, TrailingSignatureIsAnEmptyStream) {
  const auto a = write_units(units_of(1, 32, 24));
  const Read r = read_all(cat(a, {a.begin(), a.begin() + 8}));
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.units.size(), 1u);
}

// Inserts `chunk` before chunk `at` of a stream and fixes the unit sizes.
std::vector<std::uint8_t> with_chunk(EditableStream s, int at, EditableChunk chunk) {
  s.chunks.insert(s.chunks.begin() + at, std::move(chunk));
  s.fix_unit_sizes();
  return s.join();
}

TEST(BitstreamAncillary, MalformedOrMisplacedCorrespondencesNeverDamageTheUnit) {
  const EditableStream s = EditableStream::split(write_units(units_of(1, 32, 24, 2)));
  const int corr = s.find("corr");
  ASSERT_GE(corr, 0);
  EditableChunk bad_view = s.chunks[corr];
  bad_view.payload[4 + 8] = 0x00;  // entry 0's other_view = 7 of 2 views
  bad_view.payload[4 + 9] = 0x07;
  EditableChunk bad_length = s.chunks[corr];
  bad_length.payload.pop_back();
  EditableStream without = s;
  without.chunks.erase(without.chunks.begin() + corr);
  without.fix_unit_sizes();
  const std::vector<std::vector<std::uint8_t>> cases = {
      with_chunk(without, corr, bad_view),                           // malformed in its place
      with_chunk(without, corr, bad_length),                         //
      with_chunk(without, without.find("TXTR", 1), s.chunks[corr]),  // misplaced
      with_chunk(s, corr, s.chunks[corr]),                           // a second one for the view
  };
  const Read skipping = read_all(without.join());
  ASSERT_TRUE(skipping.errors.empty());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Read r = read_all(cases[i]);
    EXPECT_TRUE(r.errors.empty()) << i;  // as valid as for a decoder that skips corr
    ASSERT_EQ(r.units.size(), 1u) << i;
    EXPECT_EQ(r.units[0].info.notes.size(), 1u) << i;
  }
  const Read second = read_all(cases[3]);
  EXPECT_EQ(second.units[0].unit.views[1].correspondences.size(), 4u);  // the first one counts
}

TEST(BitstreamAncillary, MayStandAnywhereInASegment) {
  const EditableStream s = EditableStream::split(write_units(units_of(1, 32, 24)));
  EditableChunk note;
  note.type = {'n', 'o', 't', 'e'};
  note.payload = {1, 2, 3};
  for (const char* before : {"SHDR", "AUHD", "VIEW", "DLTA"}) {
    const Read r = read_all(with_chunk(s, s.find(before), note));
    EXPECT_TRUE(r.errors.empty()) << before;
    ASSERT_EQ(r.units.size(), 1u) << before;
    EXPECT_TRUE(r.units[0].info.has_stream_header) << before;
  }
}

TEST(BitstreamTimestamps, AUnitThatGoesBackCostsOnlyItself) {
  auto units = units_of(4, 32, 24);
  units[2].timestamp = 1000;  // before unit 1's 3000
  const auto bytes = write_units(units);
  const EditableStream s = EditableStream::split(bytes);
  const Read r = read_all(bytes);
  EXPECT_EQ(indices(r), (std::vector<std::uint64_t>{0, 1, 3}));
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kTimestampOutOfOrder);
  EXPECT_EQ(r.errors[0].offset, s.offset_of(s.find("AUHD", 2)));
}

TEST(BitstreamTimestamps, ADuplicatedUnitIsReportedOnce) {
  const auto three = units_of(3, 32, 24);
  const std::vector<AccessUnit> units = {three[0], three[1], three[1], three[2]};
  const Read r = read_all(write_units(units));
  EXPECT_EQ(indices(r), (std::vector<std::uint64_t>{0, 1, 2}));
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kTimestampOutOfOrder);
}

TEST(BitstreamProfiles, AFutureProfileRefusesItsStreamOnly) {
  StreamOptions every;
  every.header_interval = 1;
  EditableStream future = EditableStream::split(write_units(units_of(3, 32, 24), every));
  for (int i = 0; i < 3; ++i) future.chunks[future.find("SHDR", i)].payload[2] = 2;
  const auto b = write_units(units_of(2, 32, 24));
  const Read r = read_all(cat(future.join(), b));
  ASSERT_EQ(r.errors.size(), 1u);  // once for the stream, not once per unit
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kUnsupportedProfile);
  EXPECT_EQ(r.errors[0].offset, future.offset_of(future.find("SHDR")));
  EXPECT_EQ(indices(r), (std::vector<std::uint64_t>{0, 1}));
  EXPECT_EQ(r.units[0].info.stream, 1u);
}

TEST(BitstreamStreamHeader, ARepetitionThatDiffersCostsItsSegment) {
  StreamOptions every;
  every.header_interval = 1;
  EditableStream s = EditableStream::split(write_units(units_of(3, 32, 24), every));
  conformance::put_u32(s.chunks[s.find("SHDR", 1)].payload, 8, 25);  // another time base
  const Read r = read_all(s.join());
  EXPECT_EQ(indices(r), (std::vector<std::uint64_t>{0, 2}));
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kHeaderMismatch);
  EXPECT_EQ(r.errors[0].offset, s.offset_of(s.find("SHDR", 1)));
}

TEST(BitstreamJpegStructure, DamageIsFoundInTheMarkersWhateverTheJpegLibrary) {
  StreamOptions jpeg;
  jpeg.texture = TextureCoding::kJpeg;
  const EditableStream s = EditableStream::split(write_units(units_of(1, 32, 24), jpeg));
  const int t = s.find("TXTR");
  const auto damaged = [&](auto edit) {
    EditableStream d = s;
    edit(d.chunks[t].payload);
    d.fix_unit_sizes();
    const Read r = read_all(d.join());
    EXPECT_TRUE(r.units.empty());
    return r.errors.size() == 1 && r.errors[0].id == StreamErrorId::kPlaneDecodeFailed &&
           r.errors[0].offset == s.offset_of(t);
  };
  EXPECT_TRUE(damaged([](auto& p) { p.push_back(0); }));          // a byte after EOI
  EXPECT_TRUE(damaged([](auto& p) { p.resize(p.size() - 2); }));  // no EOI
  EXPECT_TRUE(damaged([](auto& p) { p.resize(p.size() / 2); }));  // cut in the scan
  EXPECT_TRUE(damaged([](auto& p) { p[4 + 3] = 0xC2; }));         // APP0 made a progressive SOF
  EXPECT_TRUE(read_all(s.join()).errors.empty());
}

TEST(BitstreamTruncated, AnIncompleteBodyIsTruncatedWhateverItHolds) {
  EditableStream s = EditableStream::split(write_units(units_of(1, 32, 24)));
  s.chunks[s.find("TXTR")].keep_crc = true;  // CRC 0: damaged, but the body never completes
  auto bytes = s.join();
  bytes.resize(s.offset_of(s.find("DLTA")) + 30);
  const Read r = read_all(bytes);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kTruncated);
  EXPECT_EQ(r.errors[0].offset, s.offset_of(s.find("AUHD")));
}

TEST(BitstreamDeltaMask, PaddingBitsMustBeZero) {
  const std::size_t n = 37 * 23, m = (n + 7) / 8;  // 851 samples: 5 padding bits
  std::vector<std::uint8_t> content(m + 2 * n, 0);
  EXPECT_TRUE(read_all(conformance::uniform_stream(37, 23, 1, content)).errors.empty());
  content[m - 1] = 0x01;
  const auto bytes = conformance::uniform_stream(37, 23, 1, content);
  const EditableStream s = EditableStream::split(bytes);
  const Read r = read_all(bytes);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].id, StreamErrorId::kPlaneDecodeFailed);
  EXPECT_EQ(r.errors[0].offset, s.offset_of(s.find("DLTA")));
}

// Planes given back (StreamReader::recycle) and scribbled over decode to exactly what fresh
// ones do, for lossless and JPEG textures alike.
TEST(BitstreamReader, RecycledPlanesDecodeToTheSamePlanes) {
  for (const TextureCoding coding : {TextureCoding::kLossless, TextureCoding::kJpeg}) {
    StreamOptions o;
    o.texture = coding;
    testing::expect_recycled_planes_decode_alike(testing::write_units(units_of(4, 37, 23, 2), o));
  }
}

}  // namespace
}  // namespace stereocast
