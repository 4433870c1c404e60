// Raw volumes behind MetaImage and NRRD headers, streamed slice by slice (plain or zlib/gzip).
#include "geometry/RawVolume.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "engine/Errors.h"

namespace hfdib {
namespace {

namespace fs = std::filesystem;

/// Layout of the voxel data a header describes.
struct RawLayout {
  std::string header;  // for messages
  std::array<int, 3> dims{0, 0, 0};
  int bits = 8;
  bool bigEndian = false;
  double voxelSize_m = 0;
  std::string raw;          // data file path (the header itself for MetaImage LOCAL)
  std::int64_t offset = 0;  // bytes before the data; -1: the data are the file's last bytes
  bool compressed = false;  // zlib or gzip stream (inflate detects which)
  std::int64_t inflatedSkip = 0;  // bytes of the inflated stream before the voxels (NRRD)
};

/// Header or byte skips beyond this are refused (1 TiB; no header is that long).
constexpr std::int64_t kMaxSkipBytes = std::int64_t(1) << 40;

std::string trimmed(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r"));
  s.erase(s.find_last_not_of(" \t\r") + 1);
  return s;
}

/// The "key<sep>value" lines of a header (NRRD: ':'; MetaImage: '='), '#' comments. Reading stops
/// after the line whose key is `lastKey` (MetaImage's ElementDataFile; LOCAL data follow it).
struct HeaderKeys {
  std::string header;
  std::map<std::string, std::string> values;
  std::int64_t endOffset = 0;  // bytes up to and including the line of lastKey

  HeaderKeys(const std::string& path, char separator, const std::string& lastKey = "")
      : header(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(fmt::format("cannot open '{}'", path));
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] == '#') continue;
      const auto sep = line.find(separator);
      if (sep == std::string::npos) continue;
      const std::string key = trimmed(line.substr(0, sep));
      values[key] = trimmed(line.substr(sep + 1));
      if (!lastKey.empty() && key == lastKey) {
        endOffset = in.tellg();  // -1 when the line ends the file without a newline
        break;
      }
    }
  }
  bool has(const std::string& key) const { return values.count(key) > 0; }
  /// The value of key (empty if absent).
  std::string get(const std::string& key) const { return has(key) ? values.at(key) : ""; }
  /// The value of a required key; InputError naming the header and key if absent.
  const std::string& need(const std::string& key) const {
    if (!has(key)) throw InputError(fmt::format("'{}': missing key '{}'", header, key));
    return values.at(key);
  }
  /// The whole numbers of key (all of its text), or InputError naming key and what it must be.
  std::vector<long long> integers(const std::string& key, const std::string& what) const {
    std::istringstream in(need(key));
    std::vector<long long> v;
    std::string word;
    while (in >> word) {
      std::size_t used = 0;
      long long x = 0;
      try {
        x = std::stoll(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size())
        throw InputError(fmt::format("'{}': {} '{}' must be {}", header, key, get(key), what));
      v.push_back(x);
    }
    return v;
  }
  /// Three voxel counts from a 3-dimensional header (the dimension key must read "3").
  std::array<int, 3> dims(const std::string& dimensionKey, const std::string& sizesKey) const {
    if (need(dimensionKey) != "3")
      throw InputError(fmt::format("'{}': {} must be 3 (got '{}')", header, dimensionKey,
                                   get(dimensionKey)));
    const std::string what = "three whole numbers of voxels from 1 to 2147483647";
    const auto v = integers(sizesKey, what);
    if (v.size() != 3 || *std::min_element(v.begin(), v.end()) <= 0 ||
        *std::max_element(v.begin(), v.end()) > 2147483647LL)
      throw InputError(fmt::format("'{}': {} '{}' must be {}", header, sizesKey, get(sizesKey), what));
    return {int(v[0]), int(v[1]), int(v[2])};
  }
  /// The numbers of key, with '(', ')' and ',' read as blanks.
  std::vector<double> numbers(const std::string& key) const {
    std::string text = need(key);
    for (char& c : text)
      if (c == '(' || c == ')' || c == ',') c = ' ';
    std::istringstream in(text);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    return v;
  }
};

/// The voxel edge from three spacings ("sx sy sz") or three axis vectors (NRRD space
/// directions, 9 numbers): the axes must be the grid's (a diagonal matrix) and the spacings equal.
double isotropicSpacing(const HeaderKeys& keys, const std::string& key, double unit_m) {
  const auto v = keys.numbers(key);
  double s[3] = {0, 0, 0};
  if (v.size() == 3) s[0] = v[0], s[1] = v[1], s[2] = v[2];
  if (v.size() == 9) {
    for (int i = 0; i < 9; ++i)
      if (i % 4 != 0 && v[i] != 0)
        throw InputError(fmt::format(
            "'{}': {} '{}' is not diagonal: rotated scans are not supported (resample the scan "
            "onto its axes first)",
            keys.header, key, keys.get(key)));
    s[0] = v[0], s[1] = v[4], s[2] = v[8];
  }
  if (!(s[0] > 0) || std::abs(s[0] - s[1]) > 1e-6 * s[0] || std::abs(s[0] - s[2]) > 1e-6 * s[0])
    throw InputError(fmt::format("'{}': {} '{}' must give three equal positive spacings",
                                 keys.header, key, keys.get(key)));
  return s[0] * unit_m;
}

RawLayout parseMetaImage(const std::string& header, double voxelSize_m, double spacingUnit_m) {
  const HeaderKeys keys(header, '=', "ElementDataFile");
  RawLayout l;
  l.header = header;
  if (keys.has("ObjectType") && keys.get("ObjectType") != "Image")
    throw InputError(fmt::format("'{}': ObjectType '{}' is not supported (Image)", header,
                                 keys.get("ObjectType")));
  l.dims = keys.dims("NDims", "DimSize");
  const std::string type = keys.need("ElementType");
  if (type == "MET_UCHAR")
    l.bits = 8;
  else if (type == "MET_USHORT")
    l.bits = 16;
  else
    throw InputError(
        fmt::format("'{}': unsupported ElementType {} (MET_UCHAR or MET_USHORT)", header, type));
  if (keys.has("ElementNumberOfChannels") && keys.get("ElementNumberOfChannels") != "1")
    throw InputError(fmt::format(
        "'{}': ElementNumberOfChannels = {} is not supported (one grey channel)", header,
        keys.get("ElementNumberOfChannels")));
  for (const char* key : {"TransformMatrix", "Rotation", "Orientation"}) {
    if (!keys.has(key)) continue;
    const auto m = keys.numbers(key);
    const bool identity = m.size() == 9 && m[0] == 1 && m[4] == 1 && m[8] == 1 && m[1] == 0 &&
                          m[2] == 0 && m[3] == 0 && m[5] == 0 && m[6] == 0 && m[7] == 0;
    if (!identity)
      throw InputError(fmt::format(
          "'{}': {} = {} is not the identity: rotated or flipped scans are not supported "
          "(resample the scan onto its axes first)",
          header, key, keys.get(key)));
  }
  if (keys.has("BinaryData") && keys.get("BinaryData") != "True")
    throw InputError(fmt::format("'{}': BinaryData = {} (text data) is not supported", header,
                                 keys.get("BinaryData")));
  l.bigEndian = keys.get("BinaryDataByteOrderMSB") == "True" ||
                keys.get("ElementByteOrderMSB") == "True";
  l.voxelSize_m = voxelSize_m > 0 ? voxelSize_m
                                  : isotropicSpacing(keys, "ElementSpacing", spacingUnit_m);
  l.compressed = keys.get("CompressedData") == "True";
  if (keys.has("HeaderSize")) {
    const auto skip = keys.integers("HeaderSize", "a whole number of bytes (-1: data at the end)");
    if (skip.size() != 1 || skip[0] < -1 || skip[0] > kMaxSkipBytes)
      throw InputError(fmt::format(
          "'{}': HeaderSize '{}' must be a whole number of bytes from -1 to {}", header,
          keys.get("HeaderSize"), kMaxSkipBytes));
    l.offset = skip[0];
  }
  const std::string dataFile = keys.need("ElementDataFile");
  if (dataFile == "LOCAL") {
    // The data follow the ElementDataFile line; a HeaderSize counts from the file's start.
    l.raw = header;
    if (keys.endOffset < 0)
      throw InputError(
          fmt::format("'{}': no data after the line ElementDataFile = LOCAL", header));
    if (!keys.has("HeaderSize")) l.offset = keys.endOffset;
  } else if (dataFile == "LIST" || dataFile.find('%') != std::string::npos) {
    throw InputError(fmt::format(
        "'{}': ElementDataFile '{}' (one file per slice) is not supported; use one data file",
        header, dataFile));
  } else {
    l.raw = (fs::path(header).parent_path() / dataFile).string();
  }
  if (l.compressed && l.offset < 0)
    throw InputError(fmt::format("'{}': HeaderSize = -1 needs uncompressed data", header));
  return l;
}

RawLayout parseNrrd(const std::string& header, double voxelSize_m, double spacingUnit_m) {
  const HeaderKeys keys(header, ':');
  RawLayout l;
  l.header = header;
  l.dims = keys.dims("dimension", "sizes");
  const std::string type = keys.need("type");
  if (type == "uchar" || type == "unsigned char" || type == "uint8" || type == "uint8_t")
    l.bits = 8;
  else if (type == "ushort" || type == "unsigned short" || type == "uint16" || type == "uint16_t")
    l.bits = 16;
  else
    throw InputError(fmt::format("'{}': unsupported type '{}' (uchar or ushort)", header, type));
  const std::string encoding = keys.need("encoding");
  if (encoding == "gzip" || encoding == "gz")
    l.compressed = true;
  else if (encoding != "raw")
    throw InputError(
        fmt::format("'{}': unsupported encoding '{}' (raw or gzip)", header, encoding));
  l.bigEndian = keys.get("endian") == "big";
  if (voxelSize_m > 0)
    l.voxelSize_m = voxelSize_m;
  else
    l.voxelSize_m = isotropicSpacing(keys, keys.has("spacings") ? "spacings" : "space directions",
                                     spacingUnit_m);
  if (keys.has("line skip") && keys.get("line skip") != "0")
    throw InputError(fmt::format("'{}': line skip '{}' is not supported (use byte skip)", header,
                                 keys.get("line skip")));
  if (keys.has("byte skip")) {
    const auto skip = keys.integers("byte skip", "a whole number of bytes (-1: data at the end)");
    if (skip.size() != 1 || skip[0] < -1 || skip[0] > kMaxSkipBytes ||
        (skip[0] < 0 && l.compressed))
      throw InputError(fmt::format(
          "'{}': byte skip '{}' must be a whole number of bytes from 0 to {} (or -1 for raw "
          "data)",
          header, keys.get("byte skip"), kMaxSkipBytes));
    // NRRD skips the bytes of the data, after decompression (teem's gzip reader).
    (l.compressed ? l.inflatedSkip : l.offset) = skip[0];
  }
  const std::string dataFile =
      keys.has("data file") ? keys.get("data file") : keys.need("datafile");
  l.raw = (fs::path(header).parent_path() / dataFile).string();
  return l;
}

/// A raw volume (8- or 16-bit, either byte order, plain or deflated) streamed slice by slice.
/// Compressed slices are inflated in order; asking for an earlier slice restarts the stream.
class RawReader final : public SliceReader {
 public:
  explicit RawReader(const RawLayout& layout) : layout_(layout) {
    info_.dims = layout.dims;
    info_.bitsPerSample = layout.bits;
    info_.voxelSize_m = layout.voxelSize_m;
    info_.source = layout.raw;
    const std::string& raw = layout.raw;
    const std::uint64_t bytes = std::uint64_t(layout.bits / 8);
    sliceBytes_ = std::uint64_t(layout.dims[0]) * std::uint64_t(layout.dims[1]) * bytes;
    // Limits that keep the sizes below in range: 4 GiB per slice, 16 TiB in all.
    if (sliceBytes_ > (std::uint64_t(1) << 32) ||
        std::uint64_t(layout.dims[2]) > (std::uint64_t(1) << 44) / sliceBytes_)
      throw InputError(fmt::format(
          "'{}': {} x {} x {} voxels is too large (at most 4 GiB per slice, 16 TiB in all)",
          layout.header, layout.dims[0], layout.dims[1], layout.dims[2]));
    const std::uint64_t expected = sliceBytes_ * std::uint64_t(layout.dims[2]);
    std::error_code error;
    if (!fs::exists(raw, error))
      throw IoError(fmt::format("'{}': data file '{}' not found", layout.header, raw));
    if (!fs::is_regular_file(raw, error))
      throw InputError(
          fmt::format("'{}': data file '{}' is not a regular file", layout.header, raw));
    const std::uint64_t size = fs::file_size(raw, error);
    if (error) throw IoError(fmt::format("cannot read the size of '{}': {}", raw, error.message()));
    const std::string shape =
        fmt::format("{}x{}x{} x {} bytes = {} bytes", layout.dims[0], layout.dims[1],
                    layout.dims[2], bytes, expected);
    if (layout.offset < 0) {
      if (size < expected)
        throw InputError(fmt::format("'{}': header says {}, but '{}' has {} bytes (truncated)",
                                     layout.header, shape, raw, size));
      offset_ = size - expected;
    } else {
      offset_ = std::uint64_t(layout.offset);
    }
    if (layout.compressed) {
      // A deflate stream expands at most ~1032 times.
      if (size <= offset_ || expected / 1032 > size - offset_)
        throw InputError(fmt::format(
            "'{}': header says {} compressed, but '{}' has {} bytes after the first {} "
            "(truncated)",
            layout.header, shape, raw, size > offset_ ? size - offset_ : 0, offset_));
    } else if (size != offset_ + expected) {
      throw InputError(fmt::format(
          "'{}': header says {}{}, but '{}' has {} bytes ({})", layout.header, shape,
          offset_ ? fmt::format(" after a header of {} bytes", offset_) : "", raw, size,
          size < offset_ + expected ? "truncated"
                                    : "too long: if the data follow a header, set HeaderSize "
                                      "(MetaImage; -1: the data end the file) or byte skip "
                                      "(NRRD)"));
    }
    file_.open(raw, std::ios::binary);
    if (!file_) throw IoError(fmt::format("cannot open '{}'", raw));
    if (layout.compressed) startStream();
  }
  ~RawReader() override {
    if (streaming_) inflateEnd(&stream_);
  }
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  const VolumeInfo& info() const override { return info_; }

  void readSlice(int z, std::vector<std::uint16_t>& values) override {
    buffer_.resize(sliceBytes_);
    if (layout_.compressed) {
      if (z < nextSlice_) startStream();
      while (nextSlice_ <= z) {
        inflateSlice();
        ++nextSlice_;
      }
    } else {
      file_.seekg(std::streamoff(offset_ + std::uint64_t(z) * sliceBytes_));
      file_.read(reinterpret_cast<char*>(buffer_.data()), std::streamsize(buffer_.size()));
      if (!file_) throw IoError(fmt::format("'{}': read error at slice {}", layout_.raw, z));
    }
    const std::size_t count = std::size_t(info_.dims[0]) * info_.dims[1];
    values.resize(count);
    const bool wide = info_.bitsPerSample == 16;
    for (std::size_t i = 0; i < count; ++i) {
      if (!wide)
        values[i] = buffer_[i];
      else if (layout_.bigEndian)
        values[i] = std::uint16_t(buffer_[2 * i] << 8 | buffer_[2 * i + 1]);
      else
        values[i] = std::uint16_t(buffer_[2 * i + 1] << 8 | buffer_[2 * i]);
    }
  }

 private:
  void startStream() {
    if (streaming_) inflateEnd(&stream_);
    streaming_ = false;
    stream_ = z_stream{};
    // 15 + 32: a zlib or a gzip stream, whichever the header says.
    if (inflateInit2(&stream_, 15 + 32) != Z_OK)
      throw IoError(fmt::format("'{}': cannot start zlib", layout_.raw));
    streaming_ = true;
    file_.clear();
    file_.seekg(std::streamoff(offset_));
    nextSlice_ = 0;
    inflated_ = 0;
    // Bytes of the inflated stream before the voxels, a slice at a time.
    for (std::uint64_t left = std::uint64_t(layout_.inflatedSkip); left > 0;) {
      const std::uint64_t part = std::min(left, sliceBytes_);
      inflateInto(part);
      left -= part;
    }
  }

  /// Inflates the next sliceBytes_ bytes into buffer_.
  void inflateSlice() { inflateInto(sliceBytes_); }

  /// Inflates the next `count` (<= sliceBytes_) bytes into buffer_.
  void inflateInto(std::uint64_t count) {
    buffer_.resize(sliceBytes_);
    stream_.next_out = buffer_.data();
    stream_.avail_out = 0;
    std::uint64_t left = count;
    while (left > 0) {
      const uInt chunk = uInt(std::min<std::uint64_t>(left, 1u << 30));
      stream_.avail_out = chunk;
      while (stream_.avail_out > 0) {
        if (stream_.avail_in == 0) {
          input_.resize(1 << 16);
          file_.read(reinterpret_cast<char*>(input_.data()), std::streamsize(input_.size()));
          const std::streamsize got = file_.gcount();
          if (got <= 0) throw truncated();
          stream_.next_in = input_.data();
          stream_.avail_in = uInt(got);
        }
        const uInt before = stream_.avail_out;
        const int status = inflate(&stream_, Z_NO_FLUSH);
        inflated_ += before - stream_.avail_out;
        if (status == Z_STREAM_END && stream_.avail_out > 0) throw truncated();
        if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR)
          throw InputError(fmt::format("'{}': corrupt compressed data after {} bytes ({})",
                                       layout_.raw, inflated_,
                                       stream_.msg ? stream_.msg : zError(status)));
      }
      left -= chunk;
    }
  }

  InputError truncated() const {
    return InputError(fmt::format(
        "'{}': the compressed data end after {} of the {} bytes the header '{}' describes "
        "(truncated)",
        layout_.raw, inflated_, sliceBytes_ * std::uint64_t(info_.dims[2]), layout_.header));
  }

  RawLayout layout_;
  VolumeInfo info_;
  std::uint64_t sliceBytes_ = 0, offset_ = 0, inflated_ = 0;
  std::ifstream file_;
  std::vector<unsigned char> buffer_, input_;
  z_stream stream_{};
  bool streaming_ = false;
  int nextSlice_ = 0;
};

}  // namespace

std::unique_ptr<SliceReader> openMetaImage(const std::string& header, double voxelSize_m,
                                           double spacingUnit_m) {
  return std::make_unique<RawReader>(parseMetaImage(header, voxelSize_m, spacingUnit_m));
}

std::unique_ptr<SliceReader> openNrrd(const std::string& header, double voxelSize_m,
                                      double spacingUnit_m) {
  return std::make_unique<RawReader>(parseNrrd(header, voxelSize_m, spacingUnit_m));
}

}  // namespace hfdib
