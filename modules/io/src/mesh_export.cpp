// Binary PLY output of triangle meshes.
//
// PLY (Turk, 1994) is the mesh format every viewer of this field opens. The file is a short text
// header followed by packed little-endian records: 3 floats per vertex, then per face a uchar
// count (3) and three int indices, i.e. 13 unaligned bytes, packed here into a 1 MiB buffer and
// written in blocks. Written by hand because it is this small; atomic through AtomicFile.
// Cost: O(vertices + triangles), one pass, constant extra memory.

#include <voxnav/io/mesh_export.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include <voxnav/io/atomic_file.h>

#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__)
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the PLY writer assumes a little-endian host");
#endif
static_assert(sizeof(int) == 4 && sizeof(float) == 4, "PLY int and float are 4 bytes");

namespace voxnav::io {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

class BlockWriter {
 public:
  BlockWriter(std::FILE* f, std::string path) : f_(f), path_(std::move(path)) { buffer_.reserve(kBlock); }
  void put(const void* data, std::size_t n) {
    if (buffer_.size() + n > kBlock) flush();
    const auto* p = static_cast<const unsigned char*>(data);
    buffer_.insert(buffer_.end(), p, p + n);
  }
  void flush() {
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), f_) != buffer_.size()) fail();
    buffer_.clear();
  }
  [[noreturn]] void fail() const { throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno)); }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  std::FILE* f_;
  std::string path_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

void writeMeshPly(const std::string& path, const TriangleMesh& mesh) {
  const auto nv = static_cast<long long>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) {
        throw std::invalid_argument("writeMeshPly: triangle refers to vertex " + std::to_string(t[k]) + " of " +
                                    std::to_string(nv));
      }
    }
  }
  const std::string header = "ply\nformat binary_little_endian 1.0\ncomment voxnav triangle mesh, metres, z up\n"
                             "element vertex " + std::to_string(mesh.vertices.size()) +
                             "\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face " + std::to_string(mesh.triangles.size()) +
                             "\nproperty list uchar int vertex_indices\nend_header\n";
  AtomicFile file(path);
  {
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.tempPath().c_str(), "wb"));
    if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    BlockWriter out(f.get(), path);
    out.put(header.data(), header.size());
    for (const auto& v : mesh.vertices) out.put(v.data(), 3 * sizeof(float));
    for (const auto& t : mesh.triangles) {
      const unsigned char three = 3;
      out.put(&three, 1);
      out.put(t.data(), 3 * sizeof(int));
    }
    out.flush();
    if (std::fflush(f.get()) != 0 || std::ferror(f.get())) out.fail();
    if (std::fclose(f.release()) != 0) out.fail();
  }
  file.commit();
}

}  // namespace voxnav::io
