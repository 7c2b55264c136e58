#pragma once
/// A check of a ROS1 bag's record structure before rosbag reads it
/// (docs/bag_import.md "Damaged bags"). rosbag (librosbag-storage 1.15)
/// trusts the lengths and offsets it reads: one damaged byte in an index
/// offset, a record length or a chunk size makes it read outside its
/// buffers and crash (issue 22: a segfault in readHeaderFromBuffer). This
/// walks the file as format 2.0 defines it (wiki.ros.org/Bags/Format/2.0),
/// decompressing each chunk, and checks everything rosbag follows:
///   - every record, and every record inside a chunk, lies within its file
///     or chunk, and its header fields within the header;
///   - the fields rosbag reads have their fixed sizes (op, conn, time, ...);
///   - a chunk decompresses to exactly the size its header states;
///   - every index entry points at a message record of its connection in
///     the chunk the index follows;
///   - the bag header's index position starts its connection and chunk-info
///     records, and every chunk-info names a chunk.
/// The bag is read once more than rosbag reads it, one chunk at a time.
#include <string>

namespace skidvio::bag {

/// Throws InputError(bag_path, "byte N: ...; the bag is damaged") at the
/// first problem, N the file offset of the record (for a record inside a
/// chunk: of the chunk, and the offset inside its decompressed data).
void checkBagStructure(const std::string& bag_path);

}  // namespace skidvio::bag
