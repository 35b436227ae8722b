#include "fingering/particles/snapshot_sink.hpp"

#include <cstdio>
#include <sstream>
#include <vector>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "hdf5_layout.hpp"

namespace fingering::particles {
namespace fs = std::filesystem;
namespace {

namespace L = detail::layout;

/// One gas grid of the XDMF file: cell data on a 3DCoRectMesh (ParaView: "Cell Data").
struct GasXdmf {
  std::size_t snapshot = 0;  ///< index of the snapshot group holding /gas
  double time = 0.0;
  GasFields grid;  ///< cells, origin and spacing (values not needed)
};

std::string xdmf_text(const std::vector<double>& times,
                      std::size_t n,
                      const std::vector<GasXdmf>& gas) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
       "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto item = [&](const char* path_in_group,
                  std::size_t k,
                  const char* dims,
                  const char* type,
                  int precision) {
    x << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
      << precision << "\" Format=\"HDF\">particles.h5:" << L::snapshot_path(k) << path_in_group
      << "</DataItem>\n";
  };
  const std::string n1 = std::to_string(n), n3 = n1 + " 3";
  for (std::size_t k = 0; k < times.size(); ++k) {
    x << "   <Grid Name=\"step" << k << "\" GridType=\"Uniform\">\n";
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", times[k]);
    x << "    <Time Value=\"" << t << "\"/>\n";
    x << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
    x << "    <Geometry GeometryType=\"XYZ\">\n";
    item(L::kPosition, k, n3.c_str(), "Float", 8);
    x << "    </Geometry>\n";
    const struct {
      const char* name;
      const char* kind;
      bool vec;
      const char* type;
      int precision;
    } attrs[] = {{L::kVelocity, "Vector", true, "Float", 8},
                 {L::kOmega, "Vector", true, "Float", 8},
                 {L::kForce, "Vector", true, "Float", 8},
                 {L::kRadius, "Scalar", false, "Float", 8},
                 {L::kType, "Scalar", false, "Int", 4},
                 {L::kId, "Scalar", false, "Int", 8}};
    for (const auto& a : attrs) {
      x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.kind
        << "\" Center=\"Node\">\n";
      item(a.name, k, a.vec ? n3.c_str() : n1.c_str(), a.type, a.precision);
      x << "    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n";
  if (!gas.empty()) {
    x << "  <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const GasXdmf& g : gas) {
      const auto& c = g.grid.cells;
      const std::string cells =
          std::to_string(c[2]) + " " + std::to_string(c[1]) + " " + std::to_string(c[0]);
      const std::string nodes = std::to_string(c[2] + 1) + " " + std::to_string(c[1] + 1) + " " +
                                std::to_string(c[0] + 1);
      char buf[256];
      std::snprintf(buf, sizeof buf, "%.17g", g.time);
      x << "   <Grid Name=\"gas" << g.snapshot << "\" GridType=\"Uniform\">\n";
      x << "    <Time Value=\"" << buf << "\"/>\n";
      x << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nodes << "\"/>\n";
      x << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
      std::snprintf(buf,
                    sizeof buf,
                    "%.17g %.17g %.17g",
                    g.grid.origin_m.z(),
                    g.grid.origin_m.y(),
                    g.grid.origin_m.x());
      x << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
           "Format=\"XML\">"
        << buf << "</DataItem>\n";
      std::snprintf(buf,
                    sizeof buf,
                    "%.17g %.17g %.17g",
                    g.grid.spacing_m.z(),
                    g.grid.spacing_m.y(),
                    g.grid.spacing_m.x());
      x << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
           "Format=\"XML\">"
        << buf << "</DataItem>\n";
      x << "    </Geometry>\n";
      const std::string path = L::snapshot_path(g.snapshot) + L::kGas + "/";
      for (const auto& [name, vec] : {std::pair<const char*, bool>{L::kVoidFraction, false},
                                      {L::kPressure, false},
                                      {L::kGasVelocity, true}}) {
        x << "    <Attribute Name=\"gas_" << name << "\" AttributeType=\""
          << (vec ? "Vector" : "Scalar") << "\" Center=\"Cell\">\n";
        x << "     <DataItem Dimensions=\"" << cells << (vec ? " 3" : "")
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">particles.h5:" << path << name
          << "</DataItem>\n";
        x << "    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n";
  }
  x << " </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace

std::string Hdf5RunSink::part_name(std::int64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "part_%06lld.h5", static_cast<long long>(k));
  return buf;
}

Hdf5RunSink::Hdf5RunSink(fs::path dir, Hdf5WriteOptions options, std::int64_t committed)
    : dir_(std::move(dir)), parts_(dir_ / ".parts"), options_(options), committed_(committed) {
  fs::create_directories(parts_);
}

Hdf5RunSink::~Hdf5RunSink() = default;

void Hdf5RunSink::write(const Snapshot& s, const Contacts& contacts, const GasFields* gas) {
  if (!open_)
    open_ = std::make_unique<Hdf5SnapshotWriter>(parts_ / part_name(committed_ + 1), options_);
  open_->write(s, &contacts, gas != nullptr && !gas->empty() ? gas : nullptr);
}

void Hdf5RunSink::commit() {
  if (!open_) return;
  open_->commit();
  open_.reset();
  ++committed_;
}

void Hdf5RunSink::drop_uncommitted(const std::string& what) {
  for (const auto& entry : fs::directory_iterator(parts_)) {
    const std::string name = entry.path().filename().string();
    long long k = 0;
    if (std::sscanf(name.c_str(), "part_%lld.h5", &k) == 1 && k <= committed_ &&
        name == part_name(k))
      continue;
    fs::remove_all(entry.path());
  }
  for (std::int64_t k = 1; k <= committed_; ++k)
    if (!fs::exists(parts_ / part_name(k)))
      throw InputError(what + ": snapshot part " + part_name(k) + " is missing");
}

std::size_t Hdf5RunSink::finish(const std::string& retry) {
  commit();
  // Built in memory, a file needs about twice its size (lib/h5); one larger than a quarter of
  // the memory limit (a long run of a large bed: the paper preset's 5 s are ~15 GB) goes
  // straight to disk once the disk is known to hold it (the parts' size: the same data, the
  // same compression). A merge that fails leaves the parts and the last checkpoint.
  double part_bytes = 0.0;
  for (std::int64_t k = 1; k <= committed_; ++k)
    part_bytes += static_cast<double>(fs::file_size(parts_ / part_name(k)));
  Hdf5WriteOptions merged = options_;
  merged.in_memory = part_bytes < 0.25 * static_cast<double>(default_memory_limit_bytes());
  if (!merged.in_memory)
    require_free_space(dir_,
                       1.05 * part_bytes + 64.0 * 1024 * 1024,
                       "merging the snapshots into " + (dir_ / "particles.h5").string(),
                       "they stay in " + parts_.string() + "; free some space, then " + retry);
  std::vector<double> times;
  std::vector<GasXdmf> gas_grids;
  std::size_t n = 0;
  {
    Hdf5SnapshotWriter out(dir_ / "particles.h5", merged);
    for (std::int64_t k = 1; k <= committed_; ++k) {
      Hdf5SnapshotReader in(parts_ / part_name(k));
      Snapshot s;
      Contacts cts;
      GasFields g;
      while (in.next(s, &cts, &g)) {
        s.source = "fingering simulate, step " + std::to_string(s.step);
        cts.source = s.source;
        if (!g.empty()) {
          GasXdmf x{times.size(), s.time_s, GasFields{}};
          x.grid.cells = g.cells;
          x.grid.origin_m = g.origin_m;
          x.grid.spacing_m = g.spacing_m;
          gas_grids.push_back(std::move(x));
        }
        times.push_back(s.time_s);
        n = s.size();
        out.write(s, &cts, g.empty() ? nullptr : &g);
      }
    }
    out.commit();
  }
  write_text_atomically(dir_ / "particles.xdmf", xdmf_text(times, n, gas_grids));
  return times.size();
}

void Hdf5RunSink::remove_parts() { fs::remove_all(parts_); }

}  // namespace fingering::particles
