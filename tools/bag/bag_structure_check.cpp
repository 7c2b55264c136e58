#include "tools/bag/bag_structure_check.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace skidvio::bag {

namespace {

// Record ops of format 2.0.
constexpr std::uint8_t kOpMessageData = 0x02;
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;
constexpr std::uint64_t kVersionLineBytes = 13;  // "#ROSBAG V2.0\n", checked by checkIsRosBag
/// Record headers are a few short fields; a longer one is a damaged length.
constexpr std::uint32_t kMaxHeaderBytes = 1u << 20;
/// rosbag allocates a chunk's stated size at once; more than this is a damaged size.
constexpr std::uint32_t kMaxChunkBytes = 1u << 30;
constexpr std::uint32_t kIndexEntryBytes = 12;      // time, offset
constexpr std::uint32_t kChunkInfoEntryBytes = 8;   // conn, count
constexpr std::uint32_t kNanosecondsPerSecond = 1000000000;

std::uint32_t u32At(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, sizeof v);  // little-endian, as rosbag reads it on this host
  return v;
}

/// One record: where it starts, its header fields and where its data lies,
/// all offsets in the bytes it was read from (the file, or a chunk's data).
struct Record {
  std::uint64_t pos = 0;
  std::uint8_t op = 0;
  std::map<std::string, std::string> fields;
  std::uint64_t data_pos = 0;
  std::uint32_t data_len = 0;
  std::uint64_t end() const { return data_pos + data_len; }
};

/// Parses the record at `pos` of a byte source of `size` bytes, reading
/// through `read(pos, n)`; the problem, or "" when it is well-formed.
template <class Read>
std::string parseRecord(std::uint64_t pos, std::uint64_t size, Read read, Record& r);

/// Splits header bytes into name=value fields; the problem, or "".
std::string parseFields(std::string_view header, std::map<std::string, std::string>& fields) {
  std::size_t i = 0;
  while (i < header.size()) {
    if (header.size() - i < 4) return "a header field length runs past its header";
    const std::uint32_t len = u32At(header, i);
    i += 4;
    if (len > header.size() - i) return "a header field runs past its header";
    const std::string_view field = header.substr(i, len);
    const std::size_t eq = field.find('=');
    if (eq == std::string_view::npos || eq == 0) return "a header field without a name=value";
    fields[std::string(field.substr(0, eq))] = std::string(field.substr(eq + 1));
    i += len;
  }
  return "";
}

template <class Read>
std::string parseRecord(std::uint64_t pos, std::uint64_t size, Read read, Record& r) {
  r = Record{};
  r.pos = pos;
  if (size - pos < 4) return "a record header length runs past the end";
  const std::uint32_t header_len = u32At(read(pos, 4), 0);
  if (header_len > kMaxHeaderBytes) return "a record header of " + std::to_string(header_len) + " bytes";
  if (size - pos - 4 < static_cast<std::uint64_t>(header_len) + 4) return "a record header runs past the end";
  const std::string header_and_len = read(pos + 4, header_len + 4);
  const std::string problem = parseFields(std::string_view(header_and_len).substr(0, header_len), r.fields);
  if (!problem.empty()) return problem;
  const auto op = r.fields.find("op");
  if (op == r.fields.end() || op->second.size() != 1) return "a record without a one-byte op field";
  r.op = static_cast<std::uint8_t>(op->second[0]);
  r.data_len = u32At(header_and_len, header_len);
  r.data_pos = pos + 4 + header_len + 4;
  if (r.data_len > size - r.data_pos) return "a record's data of " + std::to_string(r.data_len) + " bytes runs past the end";
  return "";
}

class BagStructureCheck {
 public:
  explicit BagStructureCheck(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path, "cannot open the bag");
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }

  void run();

 private:
  /// A chunk's message records: offset in its decompressed data -> connection.
  struct Chunk {
    std::uint64_t pos = 0;
    std::map<std::uint64_t, std::uint32_t> messages;
  };

  [[noreturn]] void fail(std::uint64_t pos, const std::string& problem) const {
    throw InputError(path_, "byte " + std::to_string(pos) + ": " + problem + "; the bag is damaged");
  }
  std::string readFile(std::uint64_t pos, std::uint64_t n) {
    std::string bytes(n, '\0');
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(bytes.data(), static_cast<std::streamsize>(n));
    if (!in_) fail(pos, "cannot read " + std::to_string(n) + " bytes");
    return bytes;
  }
  const std::string& field(const Record& r, const char* name, std::size_t size, std::uint64_t where) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end()) fail(where, "record op " + std::to_string(r.op) + " has no field '" + name + "'");
    if (size > 0 && it->second.size() != size)
      fail(where, "field '" + std::string(name) + "' of record op " + std::to_string(r.op) + " has " +
                      std::to_string(it->second.size()) + " bytes, not " + std::to_string(size));
    return it->second;
  }
  std::uint32_t u32(const Record& r, const char* name, std::uint64_t where) const {
    return u32At(field(r, name, 4, where), 0);
  }
  std::uint64_t u64(const Record& r, const char* name, std::uint64_t where) const {
    const std::string& bytes = field(r, name, 8, where);
    std::uint64_t v = 0;
    std::memcpy(&v, bytes.data(), sizeof v);
    return v;
  }
  /// A ros::Time (sec, nsec): nsec >= 1e9 makes ros::Time throw std::runtime_error.
  void checkTime(std::string_view bytes, std::uint64_t where) const {
    if (u32At(bytes, 4) >= kNanosecondsPerSecond) fail(where, "a time with nanoseconds >= 1e9");
  }
  void checkTimeField(const Record& r, const char* name, std::uint64_t where) const {
    checkTime(field(r, name, 8, where), where);
  }
  Record fileRecord(std::uint64_t pos) {
    Record r;
    const std::string problem = parseRecord(pos, size_, [this](std::uint64_t p, std::uint64_t n) { return readFile(p, n); }, r);
    if (!problem.empty()) fail(pos, problem);
    return r;
  }
  std::string decompress(const Record& chunk, const std::string& compression, std::uint32_t size);
  Chunk checkChunk(const Record& chunk);
  void checkIndex(const Record& index, const Chunk& chunk);

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

std::string BagStructureCheck::decompress(const Record& chunk, const std::string& compression, std::uint32_t size) {
  std::string data = readFile(chunk.data_pos, chunk.data_len);
  if (compression == "none") {
    if (data.size() != size)
      fail(chunk.pos, "an uncompressed chunk of " + std::to_string(data.size()) + " bytes states " + std::to_string(size));
    return data;
  }
  // Not zero-filled: a damaged size must not cost its memory unless the data fills it.
  const std::unique_ptr<char[]> out(new char[size]);
  unsigned int out_len = size;
  const bool ok = compression == "bz2"
                      ? BZ2_bzBuffToBuffDecompress(out.get(), &out_len, data.data(), chunk.data_len, 0, 0) == BZ_OK
                      : roslz4_buffToBuffDecompress(data.data(), chunk.data_len, out.get(), &out_len) == ROSLZ4_OK;
  if (!ok || out_len != size)
    fail(chunk.pos, "a " + compression + " chunk that does not decompress to its stated " + std::to_string(size) + " bytes");
  return std::string(out.get(), out_len);
}

BagStructureCheck::Chunk BagStructureCheck::checkChunk(const Record& r) {
  const std::string& compression = field(r, "compression", 0, r.pos);
  if (compression != "none" && compression != "bz2" && compression != "lz4")
    fail(r.pos, "a chunk compressed with '" + compression + "' (rosbag reads none, bz2 and lz4)");
  const std::uint32_t size = u32(r, "size", r.pos);
  if (size > kMaxChunkBytes) fail(r.pos, "a chunk stating " + std::to_string(size) + " bytes");
  const std::string data = decompress(r, compression, size);
  Chunk chunk;
  chunk.pos = r.pos;
  const auto read = [&data](std::uint64_t p, std::uint64_t n) { return data.substr(p, n); };
  for (std::uint64_t pos = 0; pos < data.size();) {
    Record inner;
    const std::string where = "offset " + std::to_string(pos) + " of the chunk: ";
    const std::string problem = parseRecord(pos, data.size(), read, inner);
    if (!problem.empty()) fail(r.pos, where + problem);
    if (inner.op == kOpMessageData) {
      chunk.messages[pos] = u32(inner, "conn", r.pos);
      checkTimeField(inner, "time", r.pos);
    } else if (inner.op == kOpConnection) {
      u32(inner, "conn", r.pos);
      field(inner, "topic", 0, r.pos);
    } else {
      fail(r.pos, where + "a record of op " + std::to_string(inner.op) + " inside a chunk");
    }
    pos = inner.end();
  }
  return chunk;
}

void BagStructureCheck::checkIndex(const Record& r, const Chunk& chunk) {
  if (u32(r, "ver", r.pos) != 1) fail(r.pos, "an index record of a version other than 1");
  const std::uint32_t conn = u32(r, "conn", r.pos);
  const std::uint32_t count = u32(r, "count", r.pos);
  if (static_cast<std::uint64_t>(count) * kIndexEntryBytes != r.data_len)
    fail(r.pos, "an index record of " + std::to_string(count) + " entries in " + std::to_string(r.data_len) + " bytes");
  const std::string entries = readFile(r.data_pos, r.data_len);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string_view entry = std::string_view(entries).substr(std::size_t{i} * kIndexEntryBytes, kIndexEntryBytes);
    checkTime(entry, r.pos);
    const std::uint32_t offset = u32At(entry, 8);
    const auto message = chunk.messages.find(offset);
    if (message == chunk.messages.end() || message->second != conn)
      fail(r.pos, "index entry " + std::to_string(i) + " of connection " + std::to_string(conn) + " points at offset " +
                      std::to_string(offset) + " of the chunk at byte " + std::to_string(chunk.pos) +
                      ", where no message of that connection starts");
  }
}

void BagStructureCheck::run() {
  std::vector<Record> records;  // file records in order, without their data
  std::set<std::uint64_t> chunk_positions;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_infos;  // record pos, chunk_pos
  std::optional<Chunk> chunk;  // the chunk that index records belong to, while they follow it
  for (std::uint64_t pos = kVersionLineBytes; pos < size_;) {
    const Record r = fileRecord(pos);
    if (records.empty() != (r.op == kOpBagHeader)) fail(pos, "the bag header record is not the first record");
    if (r.op != kOpIndexData) chunk.reset();  // index records follow their chunk directly
    switch (r.op) {
      case kOpBagHeader:
        u64(r, "index_pos", pos);
        u32(r, "conn_count", pos);
        u32(r, "chunk_count", pos);
        break;
      case kOpChunk:
        chunk = checkChunk(r);
        chunk_positions.insert(pos);
        break;
      case kOpIndexData:
        if (!chunk) fail(pos, "an index record that does not follow a chunk");
        checkIndex(r, *chunk);
        break;
      case kOpChunkInfo:
        if (u32(r, "ver", pos) != 1) fail(pos, "a chunk info record of a version other than 1");
        checkTimeField(r, "start_time", pos);
        checkTimeField(r, "end_time", pos);
        if (static_cast<std::uint64_t>(u32(r, "count", pos)) * kChunkInfoEntryBytes != r.data_len)
          fail(pos, "a chunk info record whose count does not match its data");
        chunk_infos.emplace_back(pos, u64(r, "chunk_pos", pos));
        break;
      case kOpConnection: {
        u32(r, "conn", pos);
        field(r, "topic", 0, pos);
        std::map<std::string, std::string> connection_header;
        const std::string problem = parseFields(readFile(r.data_pos, r.data_len), connection_header);
        if (!problem.empty()) fail(pos, "connection header: " + problem);
        break;
      }
      case kOpMessageData:  // unindexed (outside chunks): rosbag 2.0 does not read it
        u32(r, "conn", pos);
        checkTimeField(r, "time", pos);
        break;
      default:
        fail(pos, "a record of unknown op " + std::to_string(r.op));
    }
    records.push_back(r);
    pos = r.end();
  }
  if (records.empty()) fail(kVersionLineBytes, "no bag header record");
  const Record& header = records.front();
  const std::uint64_t index_pos = u64(header, "index_pos", header.pos);
  if (index_pos == 0) fail(header.pos, "the bag is not indexed (a recording that was cut off: 'rosbag reindex' repairs it)");
  // rosbag reads conn_count connection records and then chunk_count chunk infos from index_pos.
  std::size_t i = 0;
  while (i < records.size() && records[i].pos != index_pos) ++i;
  if (i == records.size()) fail(header.pos, "the index position " + std::to_string(index_pos) + " is not the start of a record");
  const std::uint32_t connections = u32(header, "conn_count", header.pos);
  const std::uint32_t chunks = u32(header, "chunk_count", header.pos);
  if (records.size() - i < static_cast<std::uint64_t>(connections) + chunks)
    fail(header.pos, "the index states " + std::to_string(connections) + " connections and " + std::to_string(chunks) +
                         " chunks, more records than follow it");
  for (std::size_t k = 0; k < static_cast<std::size_t>(connections) + chunks; ++k) {
    const std::uint8_t expected = k < connections ? kOpConnection : kOpChunkInfo;
    if (records[i + k].op != expected)
      fail(records[i + k].pos, k < connections ? "expected a connection record of the index"
                                               : "expected a chunk info record of the index");
  }
  for (const auto& [info_pos, chunk_pos] : chunk_infos)
    if (chunk_positions.count(chunk_pos) == 0)
      fail(info_pos, "a chunk info naming byte " + std::to_string(chunk_pos) + ", where no chunk starts");
}

}  // namespace

void checkBagStructure(const std::string& bag_path) { BagStructureCheck(bag_path).run(); }

}  // namespace skidvio::bag
