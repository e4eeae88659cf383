// stereocast-conformance-gen OUTDIR: writes the conformance suite (spec/conformance.md):
// every stream, its expected --log, reference decodes of lossy planes and manifest.json.
// Deterministic: the same build writes the same bytes.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "conformance_scene.h"
#include "stereocast/bitstream.h"
#include "stereocast/plane_digest.h"
#include "stream_surgery.h"

namespace {

using namespace stereocast;
using conformance::EditableStream;
using conformance::make_unit;
using nlohmann::json;

std::vector<std::uint8_t> write(const std::vector<AccessUnit>& units, const StreamOptions& o) {
  StreamWriter w(o);
  for (const AccessUnit& u : units)
    if (Status s = w.add(u); !s.ok()) {
      std::cerr << "conformance-gen: " << s.to_string() << "\n";
      std::exit(2);
    }
  return w.finish();
}

std::vector<AccessUnit> units_of(int n, int w, int h, int views) {
  std::vector<AccessUnit> out;
  for (int i = 0; i < n; ++i) out.push_back(make_unit(w, h, views, i, 3000 * i));
  return out;
}

struct Suite {
  std::string dir;
  json manifest = json::array();

  void save(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    if (Status s = write_stream_file(dir + "/" + name, bytes); !s.ok()) {
      std::cerr << "conformance-gen: " << s.message() << "\n";
      std::exit(2);
    }
  }

  void valid(const std::string& name, const std::string& what,
             const std::vector<std::uint8_t>& bytes) {
    Result<DecodedStream> s = read_stream(bytes, {}, true);
    if (!s.ok() || !s->errors.empty()) {
      std::cerr << "conformance-gen: " << name << " does not read back cleanly\n";
      std::exit(2);
    }
    save(name + ".scast", bytes);
    json planes = json::array();
    std::string log;
    for (std::size_t u = 0; u < s->units.size(); ++u) {
      log += unit_log_lines(s->units[u], s->unit_info[u]);
      for (std::size_t v = 0; v < s->units[u].views.size(); ++v) {
        const ReferenceView& rv = s->units[u].views[v];
        const ViewCodingInfo& info = s->unit_info[u].views[v];
        // HEVC decodes bit-exactly (spec §13.4); JPEG only within a bound.
        const bool exact = info.texture_coding != TextureCoding::kJpeg;
        json p = {{"unit", u},
                  {"view", v},
                  {"texture_md5", md5_hex(texture_conformance_bytes(rv, info))},
                  {"texture_exact", exact},
                  {"delta_md5", md5_hex(delta_plane_bytes(rv.delta))}};
        if (info.delta_video) p["delta_picture_md5"] = md5_hex(info.delta_picture);
        if (rv.occlusion) {
          p["occlusion_md5"] = md5_hex(occlusion_layer_bytes(*rv.occlusion));
          p["occlusion_samples"] = info.occlusion_samples;
        }
        if (!exact) {
          const std::string ref =
              name + ".u" + std::to_string(u) + "v" + std::to_string(v) + ".rgb";
          save(ref, texture_plane_bytes(rv.texture));
          p["texture_reference"] = ref;
        }
        planes.push_back(p);
      }
    }
    save(name + ".log", std::vector<std::uint8_t>(log.begin(), log.end()));
    manifest.push_back({{"file", name + ".scast"},
                        {"valid", true},
                        {"description", what},
                        {"units", s->units.size()},
                        {"log", name + ".log"},
                        {"planes", planes}});
  }

  // Every stream's --log (spec §9.2): its units' lines and its errors, in stream order.
  void save_log(const std::string& name, const std::vector<DecodedUnit>& units,
                const std::vector<StreamError>& errors) {
    std::string log;
    std::size_t e = 0;
    for (const DecodedUnit& u : units) {
      while (e < errors.size() && errors[e].offset < u.info.offset)
        log += error_log_line(errors[e++]);
      log += unit_log_lines(u.unit, u.info);
    }
    while (e < errors.size()) log += error_log_line(errors[e++]);
    save(name + ".log", std::vector<std::uint8_t>(log.begin(), log.end()));
  }

  void invalid(const std::string& name, const std::string& what,
               const std::vector<std::uint8_t>& bytes) {
    StreamReader r;
    r.keep_pictures(true);
    r.push(bytes);
    r.close();
    std::vector<DecodedUnit> units;
    while (auto u = r.next()) units.push_back(std::move(*u));
    if (r.errors().empty()) {
      std::cerr << "conformance-gen: " << name << " is not invalid\n";
      std::exit(2);
    }
    save(name + ".scast", bytes);
    save_log(name, units, r.errors());
    manifest.push_back({{"file", name + ".scast"},
                        {"valid", false},
                        {"description", what},
                        {"error", stream_error_name(r.errors().front().id)},
                        {"offset", r.errors().front().offset},
                        {"intact_units", units.size()},
                        {"log", name + ".log"}});
  }
};

// Occlusion layers (spec §8.2): two units of two views with layers, and a unit whose three
// layers a decoder must ignore.
void make_occlusion_layers(Suite& s, const StreamOptions& o) {
  std::vector<AccessUnit> layered = units_of(2, 64, 48, 2);
  for (AccessUnit& u : layered)
    for (ReferenceView& rv : u.views)
      rv.occlusion = conformance::make_occlusion_layer(rv, int(u.index), 6);
  s.valid("v14_occlusion_layer",
          "two units of two 64x48 views, each with an occlusion layer 6 pixels into its box",
          write(layered, o));

  EditableStream bad = EditableStream::split(write({layered.front()}, o));
  const int first = bad.find("occl"), second = bad.find("occl", 1);
  conformance::EditableChunk copy = bad.chunks[static_cast<std::size_t>(second)];
  conformance::put_u32(bad.chunks[static_cast<std::size_t>(first)].payload, 4, 65);  // width
  // offset (f64 at byte 12) = 4.0: every sample in front of the box (δ 2/3).
  conformance::put_u64(bad.chunks[static_cast<std::size_t>(second)].payload, 12,
                       0x4010000000000000u);
  bad.chunks.insert(bad.chunks.begin() + second + 1, copy);
  bad.fix_unit_sizes();
  s.valid("v15_occlusion_ignored",
          "occlusion layers a decoder ignores: view 0's of the wrong width, view 1's in front "
          "of its surface, then a second one for view 1",
          bad.join());
}

void make_valid(Suite& s) {
  StreamOptions o;
  s.valid("v01_one_view", "one 64x48 view, lossless, one access unit",
          write(units_of(1, 64, 48, 1), o));
  std::vector<AccessUnit> two = units_of(1, 64, 48, 2);
  two[0].placement = *Placement::create(0.5, Mat3::identity(), Vec3{0, 0, 1.2});
  s.valid("v02_two_views", "two views with sparse correspondences and a placement", write(two, o));
  StreamOptions every2 = o;
  every2.header_interval = 2;
  every2.time_base = {1, 30};
  s.valid("v03_units_header_repeat", "five access units, stream header every second unit",
          write(units_of(5, 32, 24, 1), every2));
  StreamOptions jpeg = o;
  jpeg.texture = TextureCoding::kJpeg;
  jpeg.jpeg_quality = 90;
  s.valid("v04_jpeg", "JPEG texture at quality 90, two access units",
          write(units_of(2, 64, 48, 1), jpeg));
  StreamOptions none = o;
  none.texture_predictor = none.delta_predictor = Predictor::kNone;
  none.texture_subtract_green = false;
  s.valid("v05_predictor_none", "no prediction, no colour transform",
          write(units_of(1, 40, 30, 1), none));
  StreamOptions left = o;
  left.texture_predictor = left.delta_predictor = Predictor::kLeft;
  s.valid("v06_predictor_left", "left prediction with G, R-G, B-G",
          write(units_of(1, 40, 30, 1), left));
  s.valid("v07_odd_size", "37x23 view (δ mask padding), δ step for 1/20 px at baseline 0.1", [&] {
    StreamOptions q = o;
    const auto units = units_of(1, 37, 23, 1);
    q.delta_step = delta_step_for_disparity(units[0].views[0].view, 0.1, 1.0 / 20);
    return write(units, q);
  }());

  EditableStream anc = EditableStream::split(write(units_of(1, 32, 24, 1), o));
  conformance::EditableChunk extra;
  extra.type = {'n', 'o', 't', 'e'};
  extra.payload = {'s', 'k', 'i', 'p', ' ', 'm', 'e'};
  anc.chunks.insert(anc.chunks.begin() + anc.find("TXTR"), extra);
  anc.fix_unit_sizes();
  s.valid("v08_ancillary_chunk", "an unknown ancillary chunk, which a decoder skips", anc.join());

  EditableStream minor = EditableStream::split(write(units_of(1, 32, 24, 1), o));
  auto& shdr = minor.chunks[minor.find("SHDR")].payload;
  shdr[1] = 7;  // version 1.7, with 4 more header bytes a 1.0 decoder ignores
  shdr.insert(shdr.end(), {1, 2, 3, 4});
  s.valid("v09_higher_minor", "version 1.7 with an extended stream header", minor.join());

  StreamOptions other = o;
  other.time_base = {1, 30};
  auto spliced = write(units_of(1, 64, 48, 1), o);
  const auto second = write(units_of(2, 32, 24, 1), other);
  spliced.insert(spliced.end(), second.begin(), second.end());
  s.valid("v10_spliced",
          "two streams one after the other (cat a b): the second signature "
          "starts a new stream with its own header and timestamps",
          spliced);

  EditableStream ign = EditableStream::split(write(units_of(1, 32, 24, 2), o));
  auto& corr = ign.chunks[ign.find("corr")].payload;
  conformance::put_u32(corr, 4 + 8, 0x00070000u);  // entry 0 names view 7 of 2 (other_view, x)
  conformance::EditableChunk note;
  note.type = {'n', 'o', 't', 'e'};
  note.payload = {'h', 'e', 'a', 'd'};
  ign.chunks.insert(ign.chunks.begin() + ign.find("SHDR"), note);
  s.valid("v11_ancillary_ignored",
          "an unknown ancillary chunk before the SHDR and a corr naming "
          "a missing view: ancillary chunks never damage a unit (the corr is ignored)",
          ign.join());
  make_occlusion_layers(s, o);
}

// The identifiers i01-i12 do not cover, resynchronisation, splicing and duplicated units.
void make_invalid_more(Suite& s, const std::vector<std::uint8_t>& one,
                       const std::vector<std::uint8_t>& five) {
  StreamOptions o;
  const auto three = write(units_of(3, 32, 24, 1), o);
  EditableStream gap = EditableStream::split(three);
  auto garbage = gap.join();
  const std::size_t at = gap.offset_of(gap.find("SYNC", 1));
  garbage.insert(garbage.begin() + static_cast<std::ptrdiff_t>(at), {'j', 'u', 'n', 'k'});
  s.invalid("i13_missing_sync",
            "four bytes between units 0 and 1: the reader resynchronises at "
            "unit 1's SYNC and decodes all three units",
            garbage);

  EditableStream len = EditableStream::split(one);
  len.chunks[len.find("AUHD")].payload.push_back(0);
  s.invalid("i14_bad_chunk_length", "an AUHD of 29 bytes", len.join());

  EditableStream order = EditableStream::split(one);
  std::swap(order.chunks[order.find("TXTR")], order.chunks[order.find("DLTA")]);
  s.invalid("i15_unexpected_chunk", "DLTA before TXTR", order.join());

  EditableStream missing = EditableStream::split(write(units_of(1, 32, 24, 2), o));
  missing.chunks.erase(missing.chunks.begin() + missing.find("VIEW", 1), missing.chunks.end());
  missing.fix_unit_sizes();
  s.invalid("i16_missing_chunk", "a unit of two views whose body holds one", missing.join());

  StreamOptions every = o;
  every.header_interval = 1;
  EditableStream future = EditableStream::split(write(units_of(3, 32, 24, 1), every));
  for (int i = 0; i < 3; ++i) future.chunks[future.find("SHDR", i)].payload[2] = 2;
  auto refused = future.join();
  refused.insert(refused.end(), three.begin(), three.end());
  s.invalid("i17_unsupported_profile",
            "a stream of profile 2 (3 units), then a profile 0 "
            "stream: the first is refused once, the second decodes",
            refused);

  EditableStream mismatch = EditableStream::split(write(units_of(3, 32, 24, 1), every));
  conformance::put_u32(mismatch.chunks[mismatch.find("SHDR", 1)].payload, 8, 25);
  s.invalid("i18_header_mismatch", "unit 1's SHDR has another time base: units 0 and 2 decode",
            mismatch.join());

  EditableStream field = EditableStream::split(one);
  field.chunks[field.find("AUHD")].payload[18] = 0x02;  // flags bit 1, reserved
  s.invalid("i19_invalid_field", "AUHD flag bit 1 set", field.join());

  std::vector<AccessUnit> placed = units_of(1, 32, 24, 1);
  placed[0].placement = *Placement::create(1.0, Mat3::identity(), Vec3{0, 0, 1});
  EditableStream plac = EditableStream::split(write(placed, o));
  plac.chunks[plac.find("PLAC")].payload[0] ^= 0x80;  // scale -1
  s.invalid("i20_invalid_placement", "placement of scale -1", plac.join());

  s.invalid("i21_decoded_size_exceeded",
            "two 8192x8192 views, each within the budget of 2^26 "
            "samples, together twice it: refused at view 1 before any plane is allocated",
            conformance::uniform_stream(8192, 8192, 2));

  const std::vector<AccessUnit> units3 = units_of(3, 32, 24, 1);
  const std::vector<AccessUnit> dup = {units3[0], units3[1], units3[1], units3[2]};
  s.invalid("i22_duplicated_unit",
            "unit 1 sent twice: the copy's timestamp is not after the "
            "last unit's, it alone is lost",
            write(dup, o));

  EditableStream crc = EditableStream::split(five);
  const int t = crc.find("TXTR", 1);
  crc.chunks[t].keep_crc = true;
  crc.chunks[t].crc = 0x12345678u;
  s.invalid("i23_resync", "five units, unit 1's texture CRC wrong: units 0, 2, 3, 4 decode",
            crc.join());

  const std::size_t n = 37 * 23, m = (n + 7) / 8;
  std::vector<std::uint8_t> content(m + 2 * n, 0);
  content[m - 1] = 0x01;  // the last of the 5 padding bits
  s.invalid("i24_mask_padding", "a δ mask padding bit set (37x23 view)",
            conformance::uniform_stream(37, 23, 1, content));

  StreamOptions jpeg = o;
  jpeg.texture = TextureCoding::kJpeg;
  EditableStream eoi = EditableStream::split(write(units_of(1, 32, 24, 1), jpeg));
  eoi.chunks[eoi.find("TXTR")].payload.push_back(0);
  eoi.fix_unit_sizes();
  s.invalid("i25_jpeg_after_eoi", "a byte after the JPEG texture's EOI", eoi.join());

  auto cut = three;
  cut.resize(cut.size() - 100);
  cut.insert(cut.end(), three.begin(), three.end());
  s.invalid("i26_cut_then_spliced",
            "a stream cut inside unit 2, then another stream: unit 2 is "
            "lost, the second stream decodes",
            cut);
}

void make_invalid(Suite& s) {
  StreamOptions o;
  const auto one = write(units_of(1, 64, 48, 1), o);
  StreamOptions every2 = o;
  every2.header_interval = 2;
  const auto five = write(units_of(5, 32, 24, 1), every2);

  EditableStream cut = EditableStream::split(five);
  auto truncated = five;
  truncated.resize(cut.offset_of(cut.find("TXTR", 3)) + 40);
  s.invalid("i01_truncated", "five units cut inside unit 3's texture", truncated);

  EditableStream crc = EditableStream::split(one);
  const int t = crc.find("TXTR");
  crc.chunks[t].keep_crc = true;
  crc.chunks[t].crc = 0x12345678u;  // not the CRC of this chunk (invalid() checks it fails)
  s.invalid("i02_bad_crc", "texture chunk with a wrong CRC", crc.join());

  EditableStream crit = EditableStream::split(one);
  conformance::EditableChunk quux;
  quux.type = {'Q', 'U', 'U', 'X'};
  quux.payload = {0};
  crit.chunks.insert(crit.chunks.begin() + crit.find("DLTA"), quux);
  crit.fix_unit_sizes();
  s.invalid("i03_unknown_critical", "an unknown critical chunk inside the unit", crit.join());

  EditableStream major = EditableStream::split(one);
  major.chunks[major.find("SHDR")].payload[0] = 2;
  s.invalid("i04_unknown_major", "stream version 2.0", major.join());

  EditableStream huge = EditableStream::split(one);
  conformance::put_u32(huge.chunks[huge.find("SHDR")].payload, 12, 100000);
  conformance::put_u32(huge.chunks[huge.find("SHDR")].payload, 16, 100000);
  conformance::put_u32(huge.chunks[huge.find("VIEW")].payload, 2, 100000);
  conformance::put_u32(huge.chunks[huge.find("VIEW")].payload, 6, 100000);
  s.invalid("i05_absurd_dimensions", "header and view claiming 100000x100000", huge.join());

  EditableStream len = EditableStream::split(one);
  auto oversize = len.join();
  conformance::put_u32(oversize, len.offset_of(len.find("TXTR")), 0x00FFFFF0u);
  s.invalid("i06_oversize_length", "texture chunk length far past the unit's end", oversize);

  EditableStream overlap = EditableStream::split(one);
  auto& auhd = overlap.chunks[overlap.find("AUHD")].payload;
  overlap.fix_unit_sizes();
  conformance::put_u64(auhd, 20, 200);  // the unit "ends" inside its texture chunk
  s.invalid("i07_overlapping_lengths", "unit size ending inside one of its chunks", overlap.join());

  auto sig = one;
  sig[1] = 'X';
  s.invalid("i08_bad_signature", "wrong signature", sig);

  EditableStream nohdr = EditableStream::split(one);
  nohdr.chunks.erase(nohdr.chunks.begin() + nohdr.find("SHDR"));
  s.invalid("i09_missing_header", "access unit without a stream header", nohdr.join());

  EditableStream cam = EditableStream::split(one);
  auto& view = cam.chunks[cam.find("VIEW")].payload;
  // O.z (bytes 2+4+4+9·8 .. ) negated: det P < 0, the image plane behind C.
  view[10 + 11 * 8] ^= 0x80;
  s.invalid("i10_invalid_camera", "camera with det P < 0", cam.join());

  EditableStream beyond = EditableStream::split(one);
  conformance::put_u32(beyond.chunks[beyond.find("SHDR")].payload, 12, 32);
  s.invalid("i11_view_beyond_header", "view wider than the stream header allows", beyond.join());

  EditableStream plane = EditableStream::split(one);
  plane.chunks[plane.find("TXTR")].payload.pop_back();
  plane.fix_unit_sizes();
  s.invalid("i12_bad_plane_data", "texture zstd frame one byte short", plane.join());
  make_invalid_more(s, one, five);
}

}  // namespace

// The video profile (spec §13): 64x48 views (pictures padded to 64x64), units 1/30 s apart,
// a random-access unit every third. x265 on one thread, so that the suite reproduces.
StreamOptions video_options() {
  StreamOptions o;
  VideoOptions v;
  v.frame_rate = 30;
  v.gop_seconds = 0.1;
  v.quality = 24;
  v.preset = "ultrafast";
  v.threads = 1;
  o.video = v;
  return o;
}

void make_video(Suite& s) {
  const StreamOptions o = video_options();
  const auto seven = write(units_of(7, 64, 48, 2), o);
  s.valid("v12_video", "video profile: two views, 7 units, random-access units 0, 3 and 6", seven);
  StreamOptions intra = o;
  intra.video->gop_seconds = 0;
  s.valid("v13_video_all_intra", "video profile, every unit a random-access unit (3 units)",
          write(units_of(3, 37, 23, 1), intra));

  EditableStream cut = EditableStream::split(seven);
  // Unit 1's segment removed: units 2 (predicted from it) is lost, 3 on decode.
  const int from = cut.find("SYNC", 1), to = cut.find("SYNC", 2);
  cut.chunks.erase(cut.chunks.begin() + from, cut.chunks.begin() + to);
  s.invalid("i27_reference_lost",
            "video profile, unit 1 missing: unit 2 is reported lost, units 0 and 3-6 decode",
            cut.join());

  EditableStream no_ra = EditableStream::split(seven);
  no_ra.chunks[no_ra.find("AUHD", 3)].payload[18] &= 0xFD;  // unit 3's random-access flag
  s.invalid("i28_missing_random_access",
            "video profile, unit 3 carries the stream header but is not flagged random-access: "
            "units 3-5 are lost, 0-2 and 6 decode",
            no_ra.join());

  EditableStream mapping = EditableStream::split(seven);
  auto& dlta = mapping.chunks[mapping.find("DLTA", 2)].payload;  // unit 1, view 0
  const std::uint64_t step = 0xBFF0000000000000u;                // -1.0: no mapping
  conformance::put_u64(dlta, 12, step);
  s.invalid("i29_invalid_delta_mapping",
            "video profile, unit 1's δ mapping has step -1: units 1 and 2 are lost",
            mapping.join());

  EditableStream swapped = EditableStream::split(seven);
  // Unit 3's texture carries its δ picture (10-bit 4:0:0, with its own SPS): it decodes, but
  // not to a texture. (A picture that is not random-access has no SPS of its own: the decoder
  // would read it with the texture's, so this is made at a random-access unit.)
  auto& txtr = swapped.chunks[swapped.find("TXTR", 6)].payload;
  const auto& delta = swapped.chunks[swapped.find("DLTA", 6)].payload;
  const std::uint32_t mask = std::uint32_t(delta[20]) << 24 | std::uint32_t(delta[21]) << 16 |
                             std::uint32_t(delta[22]) << 8 | delta[23];
  txtr.resize(4);
  txtr.insert(txtr.end(), delta.begin() + 24 + mask, delta.end());
  swapped.fix_unit_sizes();
  s.invalid("i30_video_picture_fails",
            "video profile, unit 3's texture holds a 10-bit 4:0:0 picture: plane_decode_failed, "
            "units 4 and 5 lost, the others decode",
            swapped.join());
}

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: stereocast-conformance-gen OUTDIR\n"
                 "Writes the conformance streams, expected logs, reference decodes and\n"
                 "manifest.json into OUTDIR (which must exist).\n";
    return argc == 2 ? 0 : 2;
  }
  Suite s;
  s.dir = argv[1];
  make_valid(s);
  make_invalid(s);
  make_video(s);
  const std::string text = s.manifest.dump(2) + "\n";
  s.save("manifest.json", std::vector<std::uint8_t>(text.begin(), text.end()));
  std::cout << "conformance-gen: " << s.manifest.size() << " streams in " << s.dir << "\n";
  return 0;
}
