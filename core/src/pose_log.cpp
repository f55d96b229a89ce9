// core/record: the pose log (pose_log.hpp). scene.json is written with the
// shortest round-trip numbers and read back with yaml-cpp (JSON is YAML);
// poses.bin is encoded byte by byte, little-endian, whatever the host.
#include "derail/pose_log.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>

#include <yaml-cpp/yaml.h>

#include "derail/json.hpp"
#include "derail/record.hpp"
#include "derail/world.hpp"

namespace derail {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPartial = ".partial";
constexpr const char* kSceneFile = "scene.json";
constexpr const char* kPosesFile = "poses.bin";
constexpr char kMagic[8] = {'D', 'R', 'L', 'P', 'O', 'S', 'E', 'S'};
constexpr std::uint32_t kVersion = 1;
constexpr double kDefaultPoseRate = 500;  // [Hz] without cameras

// --- poses.bin encoding ------------------------------------------------------

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xffu);
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((v >> (8 * i)) & 0xffu);
}
void put_f32(std::string& out, float v) { put_u32(out, std::bit_cast<std::uint32_t>(v)); }
void put_f64(std::string& out, double v) { put_u64(out, std::bit_cast<std::uint64_t>(v)); }

// Reads little-endian values from a byte buffer, checking its end.
class Bytes {
 public:
  Bytes(const std::string& data, std::string file) : data_(data), file_(std::move(file)) {}
  bool at_end() const { return pos_ == data_.size(); }
  std::size_t position() const { return pos_; }
  std::uint64_t uint(int bytes) {
    need(std::size_t(bytes));
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i)
      v |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + std::size_t(i)])) << (8 * i);
    pos_ += std::size_t(bytes);
    return v;
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(uint(8)); }
  const char* take(std::size_t n) {
    need(n);
    const char* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }

 private:
  void need(std::size_t n) const {
    if (data_.size() - pos_ < n)
      throw PoseLogError(file_ + ": truncated at byte " + std::to_string(pos_) +
                         " (expected a whole record)");
  }
  const std::string& data_;
  std::string file_;
  std::size_t pos_ = 0;
};

// --- scene.json ------------------------------------------------------------

void append_float(std::string& out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_vec(std::string& out, const Eigen::Vector3d& v) {
  out += '[';
  for (int i = 0; i < 3; ++i) {
    if (i) out += ", ";
    append_number(out, v[i]);
  }
  out += ']';
}

void append_string(std::string& out, const std::string& s) {
  out += '"';
  out += json_escape(s);
  out += '"';
}

// One object per line, so that the file reads (and diffs) object by object.
std::string scene_json(const SceneDescription& scene, const PoseLogInfo& info, long samples) {
  std::string j = "{\n  \"format\": \"derail pose log\",\n  \"version\": ";
  j += std::to_string(kVersion);
  j += ",\n  \"scenario\": ";
  append_string(j, info.scenario);
  j += ",\n  \"time_step\": ";
  append_number(j, info.time_step);
  j += ",\n  \"steps_per_sample\": ";
  j += std::to_string(info.steps_per_sample);
  j += ",\n  \"sample_interval\": ";
  append_number(j, info.sample_interval);
  j += ",\n  \"samples\": ";
  j += std::to_string(samples);
  j += ",\n  \"poses_file\": \"";
  j += kPosesFile;
  j += "\",\n  \"poses_layout\": \"header: 'DRLPOSES', u32 version, u32 dynamic object count; "
       "per sample: f64 time [s], f32 speed [m/s], a bit per dynamic object (LSB first) set when "
       "its pose follows, then those poses as f32 x y z [m], qw qx qy qz; little-endian; a pose "
       "not given is the previous sample's\",\n  \"dynamic_objects\": [";
  for (std::size_t i = 0; i < scene.dynamic_objects.size(); ++i) {
    if (i) j += ", ";
    j += std::to_string(scene.dynamic_objects[i]);
  }
  j += "],\n  \"objects\": [";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    j += i ? ",\n    " : "\n    ";
    j += "{\"name\": ";
    append_string(j, o.name);
    j += ", \"category\": ";
    append_string(j, o.category);
    j += ", \"mesh\": ";
    append_string(j, o.mesh);
    j += o.dynamic ? ", \"dynamic\": true" : ", \"dynamic\": false";
    j += ", \"colour\": [";
    for (int c = 0; c < 3; ++c) {
      if (c) j += ", ";
      append_float(j, o.colour[std::size_t(c)]);
    }
    j += "], \"position\": ";
    append_vec(j, o.pose.position);
    const Eigen::Quaterniond& q = o.pose.orientation;
    j += ", \"orientation\": [";
    const double qv[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int c = 0; c < 4; ++c) {
      if (c) j += ", ";
      append_number(j, qv[c]);
    }
    j += "], \"parts\": [";
    for (std::size_t k = 0; k < o.parts.size(); ++k) {
      const ScenePart& p = o.parts[k];
      if (k) j += ", ";
      j += p.kind == ScenePart::Kind::Box ? "{\"kind\": \"box\"" : "{\"kind\": \"cylinder_y\"";
      j += ", \"half_extents\": ";
      append_vec(j, p.half_extents);
      j += ", \"offset\": ";
      append_vec(j, p.offset);
      j += '}';
    }
    j += "]}";
  }
  j += "\n  ]\n}\n";
  return j;
}

// Strict access to the parsed scene.json: every fault names the file and key.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    std::string m = file_;
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) {
      m += ':';
      m += std::to_string(mark.line + 1);
      m += ':';
      m += std::to_string(mark.column + 1);
    }
    m += ": ";
    m += key;
    m += ": ";
    m += what;
    throw PoseLogError(m);
  }

  YAML::Node get(const YAML::Node& map, const std::string& key) const {
    if (!map.IsMap()) fail(map, key, "the enclosing value is not an object");
    YAML::Node n = map[key];
    if (!n) fail(map, key, "missing (expected a derail pose log written by this version)");
    return n;
  }

  std::string text(const YAML::Node& map, const std::string& key) const {
    const YAML::Node n = get(map, key);
    if (!n.IsScalar()) fail(n, key, "is not a string");
    return n.Scalar();
  }

  template <class T>
  T number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "is not a number");
    const std::string& s = n.Scalar();
    T v{};
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail(n, key, "'" + s + "' is not a number");
    return v;
  }
  template <class T>
  T field(const YAML::Node& map, const std::string& key) const {
    return number<T>(get(map, key), key);
  }

  bool boolean(const YAML::Node& map, const std::string& key) const {
    const std::string s = text(map, key);
    if (s != "true" && s != "false") fail(get(map, key), key, "is not true or false");
    return s == "true";
  }

  template <class T, std::size_t N>
  std::array<T, N> array(const YAML::Node& map, const std::string& key) const {
    const YAML::Node n = get(map, key);
    if (!n.IsSequence() || n.size() != N) {
      fail(n, key, "is not a list of " + std::to_string(N) + " numbers");
    }
    std::array<T, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number<T>(n[i], key);
    return out;
  }

  Eigen::Vector3d vec(const YAML::Node& map, const std::string& key) const {
    const auto a = array<double, 3>(map, key);
    return {a[0], a[1], a[2]};
  }

 private:
  std::string file_;
};

SceneDescription read_scene(const YAML::Node& root, const JsonReader& r, std::size_t* dynamic_count) {
  SceneDescription scene;
  const YAML::Node objects = r.get(root, "objects");
  if (!objects.IsSequence()) r.fail(objects, "objects", "is not a list");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node o = objects[i];
    SceneObject so;
    so.name = r.text(o, "name");
    so.category = r.text(o, "category");
    so.mesh = r.text(o, "mesh");
    so.dynamic = r.boolean(o, "dynamic");
    so.colour = r.array<float, 3>(o, "colour");
    so.pose.position = r.vec(o, "position");
    const auto q = r.array<double, 4>(o, "orientation");
    so.pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    const YAML::Node parts = r.get(o, "parts");
    if (!parts.IsSequence()) r.fail(parts, "parts", "is not a list");
    for (std::size_t k = 0; k < parts.size(); ++k) {
      ScenePart p;
      const std::string kind = r.text(parts[k], "kind");
      if (kind == "box") p.kind = ScenePart::Kind::Box;
      else if (kind == "cylinder_y") p.kind = ScenePart::Kind::CylinderY;
      else r.fail(parts[k], "kind", "'" + kind + "' is not a part kind (expected box or cylinder_y)");
      p.half_extents = r.vec(parts[k], "half_extents");
      p.offset = r.vec(parts[k], "offset");
      so.parts.push_back(p);
    }
    scene.objects.push_back(std::move(so));
  }
  const YAML::Node dyn = r.get(root, "dynamic_objects");
  if (!dyn.IsSequence()) r.fail(dyn, "dynamic_objects", "is not a list");
  for (std::size_t i = 0; i < dyn.size(); ++i) {
    const int index = r.number<int>(dyn[i], "dynamic_objects");
    if (index < 0 || std::size_t(index) >= scene.objects.size() || !scene.objects[std::size_t(index)].dynamic)
      r.fail(dyn[i], "dynamic_objects", std::to_string(index) + " is not a dynamic object's index");
    scene.dynamic_objects.push_back(index);
  }
  *dynamic_count = scene.dynamic_objects.size();
  return scene;
}

std::string read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PoseLogError(path.string() + ": cannot open (expected the pose log of a derail run)");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw PoseLogError(path.string() + ": cannot read");
  return data;
}

bool is_frame_file(const std::string& name) {
  // NNNNNN.png (six or more digits), or the same with .partial.
  std::string base = name;
  if (base.size() > 8 && base.ends_with(kPartial)) base.resize(base.size() - 8);
  if (base.size() < 10 || !base.ends_with(".png")) return false;
  return std::all_of(base.begin(), base.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

LoggedPose to_logged(const ScenePose& p) {
  LoggedPose l;
  for (int i = 0; i < 3; ++i) l.position[std::size_t(i)] = static_cast<float>(p.position[i]);
  const Eigen::Quaterniond& q = p.orientation;
  l.orientation = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                   static_cast<float>(q.z())};
  return l;
}

long pose_log_every(const Scenario& s) {
  double rate = 0;
  for (const CameraSpec& c : s.cameras) rate = std::max(rate, c.frame_rate);
  if (rate <= 0) rate = kDefaultPoseRate;
  const double dt = s.simulation.time_step;
  const double steps = s.simulation.duration / dt;
  // Clamped so that a tiny rate cannot overflow (validation bounds the steps).
  return std::max(1L, std::lround(std::min(1.0 / (rate * dt), steps + 1)));
}

PoseLogInfo pose_log_info(const Scenario& s) {
  PoseLogInfo info;
  info.scenario = s.name;
  info.time_step = s.simulation.time_step;
  info.steps_per_sample = pose_log_every(s);
  info.sample_interval = double(info.steps_per_sample) * info.time_step;
  return info;
}

// --- writer ------------------------------------------------------------------

PoseLogWriter::PoseLogWriter(const fs::path& dir, const SceneDescription& scene, PoseLogInfo info,
                             PoseObserver* observer)
    : dir_(dir), scene_(scene), info_(std::move(info)), observer_(observer) {
  const fs::path tmp = dir_ / (std::string(kPosesFile) + kPartial);
  out_.open(tmp, std::ios::binary | std::ios::trunc);
  if (!out_) throw PoseLogError("cannot write " + tmp.string());
  std::string header(kMagic, sizeof kMagic);
  put_u32(header, kVersion);
  put_u32(header, static_cast<std::uint32_t>(scene_.dynamic_objects.size()));
  out_.write(header.data(), std::streamsize(header.size()));
  if (observer_) observer_->begin(info_, scene_);
}

void PoseLogWriter::sample(const World& world) {
  if (count_ == 0) {
    sample(world.time(), vehicle_speed(world), world.dynamic_poses());
    return;
  }
  world.moving_poses(candidates_);
  append(world.time(), vehicle_speed(world), candidates_);
}

void PoseLogWriter::sample(double time, double speed, const std::vector<ScenePose>& poses) {
  if (poses.size() != scene_.dynamic_objects.size())
    throw std::logic_error("pose log: " + std::to_string(poses.size()) + " poses for " +
                           std::to_string(scene_.dynamic_objects.size()) + " dynamic objects");
  candidates_.clear();
  for (std::size_t i = 0; i < poses.size(); ++i) candidates_.push_back({int(i), poses[i]});
  append(time, speed, candidates_);
}

void PoseLogWriter::append(double time, double speed, const std::vector<IndexedPose>& candidates) {
  if (!(time > last_time_)) throw std::logic_error("pose log: sample times must increase");
  const std::size_t n = scene_.dynamic_objects.size();
  const bool first = count_ == 0;
  if (first && candidates.size() != n) throw std::logic_error("pose log: the first sample needs every pose");
  if (first) current_.poses.assign(n, LoggedPose{});
  current_.time = time;
  current_.speed = static_cast<float>(speed);

  // Record: time, speed, a bit per object whose pose changed, those poses.
  record_.clear();
  put_f64(record_, time);
  put_f32(record_, current_.speed);
  const std::size_t mask_at = record_.size();
  record_.append((n + 7) / 8, '\0');
  for (const IndexedPose& c : candidates) {
    const std::size_t i = std::size_t(c.object);
    const LoggedPose p = to_logged(c.pose);
    if (!first && p == current_.poses[i]) continue;
    current_.poses[i] = p;
    record_[mask_at + i / 8] = static_cast<char>(record_[mask_at + i / 8] | (1 << (i % 8)));
    for (const float v : p.position) put_f32(record_, v);
    for (const float v : p.orientation) put_f32(record_, v);
  }
  out_.write(record_.data(), std::streamsize(record_.size()));
  if (!out_) throw PoseLogError("cannot write " + (dir_ / kPosesFile).string() + kPartial);
  ++count_;
  last_time_ = time;
  if (observer_) observer_->sample(current_);
}

void PoseLogWriter::finish(const World& world) {
  if (world.time() > last_time_) sample(world);
  finish();
}

void PoseLogWriter::finish() {
  const fs::path bin = dir_ / kPosesFile;
  const fs::path bin_tmp = bin.string() + kPartial;
  if (!out_.flush()) throw PoseLogError("cannot write " + bin_tmp.string());
  out_.close();
  const fs::path scene = dir_ / kSceneFile;
  const fs::path scene_tmp = scene.string() + kPartial;
  {
    std::ofstream s(scene_tmp, std::ios::binary | std::ios::trunc);
    s << scene_json(scene_, info_, count_);
    if (!s.flush()) throw PoseLogError("cannot write " + scene_tmp.string());
  }
  fs::rename(scene_tmp, scene);
  fs::rename(bin_tmp, bin);
  if (observer_) observer_->end();
}

// --- reader ------------------------------------------------------------------

PoseLog read_pose_log(const fs::path& dir) {
  PoseLog log;
  const fs::path scene_path = dir / kSceneFile;
  const std::string scene_name = scene_path.string();
  const std::string scene_text = read_whole(scene_path);
  YAML::Node root;
  try {
    root = YAML::Load(scene_text);
  } catch (const YAML::Exception& e) {
    throw PoseLogError(scene_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                       std::to_string(e.mark.column + 1) + ": invalid JSON: " + e.msg);
  }
  const JsonReader r(scene_name);
  if (r.text(root, "format") != "derail pose log")
    r.fail(root, "format", "is not \"derail pose log\"");
  const auto version = r.field<std::uint32_t>(root, "version");
  if (version != kVersion)
    r.fail(root, "version", std::to_string(version) + " is not supported (expected " +
                                std::to_string(kVersion) + ")");
  log.info.scenario = r.text(root, "scenario");
  log.info.time_step = r.field<double>(root, "time_step");
  log.info.steps_per_sample = r.field<long>(root, "steps_per_sample");
  log.info.sample_interval = r.field<double>(root, "sample_interval");
  const long samples = r.field<long>(root, "samples");
  std::size_t n = 0;
  log.scene = read_scene(root, r, &n);

  const fs::path bin_path = dir / kPosesFile;
  const std::string data = read_whole(bin_path);
  Bytes b(data, bin_path.string());
  if (std::memcmp(b.take(sizeof kMagic), kMagic, sizeof kMagic) != 0)
    throw PoseLogError(bin_path.string() + ": not a derail pose log (no DRLPOSES header)");
  if (const std::uint32_t v = b.u32(); v != kVersion)
    throw PoseLogError(bin_path.string() + ": version " + std::to_string(v) + " is not supported");
  if (const std::uint32_t count = b.u32(); count != n)
    throw PoseLogError(bin_path.string() + ": " + std::to_string(count) + " dynamic objects, " +
                       scene_name + " has " + std::to_string(n));
  std::vector<LoggedPose> poses(n);
  double last = -1;
  while (!b.at_end()) {
    PoseSample s;
    s.time = b.f64();
    s.speed = b.f32();
    if (!(s.time > last))
      throw PoseLogError(bin_path.string() + ": sample " + std::to_string(log.samples.size()) +
                         " does not follow the previous one in time");
    last = s.time;
    const char* mask = b.take((n + 7) / 8);
    for (std::size_t i = 0; i < n; ++i) {
      const bool given = (static_cast<unsigned char>(mask[i / 8]) >> (i % 8)) & 1u;
      if (!given) {
        if (log.samples.empty())
          throw PoseLogError(bin_path.string() + ": the first sample lacks a pose");
        continue;
      }
      for (float& v : poses[i].position) v = b.f32();
      for (float& v : poses[i].orientation) v = b.f32();
    }
    s.poses = poses;
    log.samples.push_back(std::move(s));
  }
  if (long(log.samples.size()) != samples)
    throw PoseLogError(bin_path.string() + ": " + std::to_string(log.samples.size()) +
                       " samples, " + scene_name + " says " + std::to_string(samples));
  return log;
}

void replay(const PoseLog& log, PoseObserver& observer) {
  observer.begin(log.info, log.scene);
  for (const PoseSample& s : log.samples) observer.sample(s);
  observer.end();
}

void remove_frame_outputs(const fs::path& run_dir, const std::string& camera) {
  const fs::path frames = run_dir / "frames";
  std::error_code ec;
  if (!fs::is_directory(frames, ec)) return;
  std::vector<std::string> cameras;
  if (!camera.empty()) {
    cameras.push_back(camera);
  } else {
    for (const auto& e : fs::directory_iterator(frames, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory(ec)) cameras.push_back(name);
      else if (name.ends_with(".mp4")) cameras.push_back(name.substr(0, name.size() - 4));
      else if (name.ends_with(".mp4.partial")) cameras.push_back(name.substr(0, name.size() - 12));
    }
    std::sort(cameras.begin(), cameras.end());
    cameras.erase(std::unique(cameras.begin(), cameras.end()), cameras.end());
  }
  for (const std::string& c : cameras) {
    const fs::path dir = frames / c;
    if (fs::is_directory(dir, ec)) {
      std::vector<fs::path> doomed;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (is_frame_file(e.path().filename().string())) doomed.push_back(e.path());
      for (const fs::path& p : doomed) fs::remove(p, ec);
      fs::remove(dir, ec);  // only if now empty
    }
    fs::remove(frames / (c + ".mp4"), ec);
    fs::remove(frames / (c + ".mp4.partial"), ec);
  }
  fs::remove(frames, ec);  // only if now empty
}

}  // namespace derail
