// libFuzzer target: the toolkit's HDF5 snapshot reader (particles::Hdf5SnapshotReader), every
// snapshot and its contacts. Only InputError may come out.
//
// Structure-aware: the input does not become the file's bytes. It drives a writer (the HDF5 C
// API) that builds a well-formed HDF5 file of any content: root attributes present or not, of
// the wrong type or size ("format_version" as a string, an array, 0, INT_MAX), snapshot groups
// with odd names, datasets with the wrong rank, row or column count or element type, values
// NaN/inf/huge/negative, duplicate ids, contacts whose columns disagree. That is what our reader
// has to judge. Corrupt bytes in the file's structure exercise libhdf5's own parser instead, and
// Debian's libhdf5 1.10.8 has heap-use-after-free and leaks there (found in the first few
// hundred byte-mutated inputs, inside H5Aexists/H5Fopen; see docs/reliability.md), which no code
// of ours can prevent.
//
// Cost: ~0.9 ms of CPU an input (was 5.6 ms): the file is built in memory and taken out as an
// image (one write of a few kB to /dev/shm for the reader, which takes a path), and libhdf5's
// free lists keep its large blocks between inputs (see LLVMFuzzerTestOneInput).
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fuzz_input.hpp"

namespace {

// Growth step of the in-memory file: the files are a few kB, and each step is allocated and
// zeroed (64 kB steps made zeroing pages a tenth of the time per input).
constexpr std::size_t kCoreIncrement = 8192;

double any_double(FuzzedDataProvider& in) {
  static const double kSpecial[] = {0.0,
                                    -0.0,
                                    1e-3,
                                    0.04,
                                    -1.0,
                                    1e308,
                                    -1e308,
                                    5e-324,
                                    std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity()};
  if (in.ConsumeBool()) return in.PickValueInArray(kSpecial);
  return in.ConsumeFloatingPoint<double>();
}

std::int64_t any_int(FuzzedDataProvider& in) {
  static const std::int64_t kSpecial[] = {0,
                                          1,
                                          2,
                                          -1,
                                          7,
                                          1000000,
                                          std::numeric_limits<std::int64_t>::max(),
                                          std::numeric_limits<std::int64_t>::min(),
                                          std::numeric_limits<std::int32_t>::max()};
  if (in.ConsumeBool()) return in.PickValueInArray(kSpecial);
  return in.ConsumeIntegralInRange<std::int64_t>(-3, 40);
}

// A numeric or string attribute of `count` values (or some other count, or a string).
void attribute(hid_t obj, const char* name, FuzzedDataProvider& in, hsize_t count, bool integer) {
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0:
      return;  // missing
    case 1: {  // a string
      const std::string s = in.ConsumeRandomLengthString(24);
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, s.size() + 1);
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, type, s.c_str());
      H5Aclose(a);
      H5Sclose(space);
      H5Tclose(type);
      return;
    }
    case 2:
      count = in.ConsumeIntegralInRange<hsize_t>(1, 4);  // the wrong size, perhaps
      [[fallthrough]];
    default: {
      const bool as_double = in.ConsumeBool() ? !integer : integer ? false : true;
      std::vector<double> d(count);
      std::vector<std::int64_t> i(count);
      for (hsize_t k = 0; k < count; ++k) {
        d[k] = any_double(in);
        i[k] = any_int(in);
      }
      const hid_t space = count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr);
      const hid_t ft = as_double ? H5T_IEEE_F64LE : H5T_STD_I64LE;
      const hid_t a = H5Acreate2(obj, name, ft, space, H5P_DEFAULT, H5P_DEFAULT);
      if (as_double) {
        H5Awrite(a, H5T_NATIVE_DOUBLE, d.data());
      } else {
        H5Awrite(a, H5T_NATIVE_INT64, i.data());
      }
      H5Aclose(a);
      H5Sclose(space);
    }
  }
}

void string_attribute(hid_t obj, const char* name, FuzzedDataProvider& in, const char* usual) {
  const int pick = in.ConsumeIntegralInRange(0, 5);
  if (pick == 0) return;
  if (pick == 1) {
    attribute(obj, name, in, 1, true);  // not a string at all
    return;
  }
  const std::string s = pick <= 3 ? std::string(usual) : in.ConsumeRandomLengthString(32);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, s.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, s.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

// Dataset `name` of usually (rows) or (rows x cols); sometimes absent, another shape or type.
void dataset(hid_t group,
             const char* name,
             FuzzedDataProvider& in,
             hsize_t rows,
             hsize_t cols,
             bool integer,
             bool required) {
  if (!required && in.ConsumeBool()) return;
  if (in.ConsumeIntegralInRange(0, 9) == 0) rows = in.ConsumeIntegralInRange<hsize_t>(0, 9);
  if (in.ConsumeIntegralInRange(0, 9) == 0) cols = in.ConsumeIntegralInRange<hsize_t>(1, 4);
  int rank = cols == 1 ? 1 : 2;
  if (in.ConsumeIntegralInRange(0, 15) == 0) rank = in.ConsumeIntegralInRange(1, 3);
  const hsize_t dims[3] = {rows, cols, 2};
  const hsize_t n = rows * (rank >= 2 ? cols : 1) * (rank == 3 ? 2 : 1);
  const bool as_double = in.ConsumeIntegralInRange(0, 9) == 0 ? integer : !integer;
  std::vector<double> d(n);
  std::vector<std::int64_t> i(n);
  for (hsize_t k = 0; k < n; ++k) {
    if (in.remaining_bytes() == 0) break;
    d[k] = any_double(in);
    i[k] = any_int(in);
  }
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t ft = as_double ? H5T_IEEE_F64LE : (in.ConsumeBool() ? H5T_STD_I32LE : H5T_STD_I64LE);
  const hid_t ds = H5Dcreate2(group, name, ft, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (n > 0) {
    if (as_double) {
      H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data());
    } else {
      H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, i.data());
    }
  }
  H5Dclose(ds);
  H5Sclose(space);
}

// The file's bytes: built in memory (core driver, no backing store) and taken out as an image,
// so libhdf5 never touches the disk while writing.
std::vector<std::uint8_t> file_image(FuzzedDataProvider& in) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(fapl, kCoreIncrement, 0);
  const hid_t f = H5Fcreate("fuzz.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (f < 0) return {};
  string_attribute(f, "format", in, "fingering-particles");
  attribute(f, "format_version", in, 1, true);
  attribute(f, "snapshot_count", in, 1, true);
  if (in.ConsumeIntegralInRange(0, 9) != 0) {
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t snaps =
        in.ConsumeIntegralInRange(0, 19) == 0  // a dataset, not a group
            ? H5Dcreate2(
                  f, "snapshots", H5T_STD_I32LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
            : H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Sclose(scalar);
    const int count = in.ConsumeIntegralInRange(0, 3);
    for (int s = 0; s < count && H5Iget_type(snaps) == H5I_GROUP; ++s) {
      static const char* kNames[] = {"000000", "000001", "000002", "10", "x", "000000 "};
      const std::string name = in.ConsumeBool() ? kNames[s] : in.PickValueInArray(kNames);
      const hid_t g = H5Gcreate2(snaps, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (g < 0) continue;
      attribute(g, "step", in, 1, true);
      attribute(g, "time_s", in, 1, false);
      attribute(g, "time_known", in, 1, true);
      attribute(g, "box_lo_m", in, 3, false);
      attribute(g, "box_hi_m", in, 3, false);
      attribute(g, "box_periodic", in, 3, true);
      string_attribute(g, "origin", in, "dump.txt:1");
      const auto n = in.ConsumeIntegralInRange<hsize_t>(0, 8);
      dataset(g, "id", in, n, 1, true, in.ConsumeIntegralInRange(0, 9) != 0);
      dataset(g, "type", in, n, 1, true, false);
      dataset(g, "position", in, n, 3, false, in.ConsumeIntegralInRange(0, 9) != 0);
      for (const char* v : {"velocity", "force", "omega"}) dataset(g, v, in, n, 3, false, false);
      for (const char* v : {"radius", "mass", "density"}) dataset(g, v, in, n, 1, false, false);
      if (in.ConsumeBool()) {
        const hid_t c = H5Gcreate2(g, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        attribute(c, "step", in, 1, true);
        const auto m = in.ConsumeIntegralInRange<hsize_t>(0, 6);
        dataset(c, "id_i", in, m, 1, true, in.ConsumeIntegralInRange(0, 9) != 0);
        dataset(c, "id_j", in, m, 1, true, in.ConsumeIntegralInRange(0, 9) != 0);
        dataset(c, "force", in, m, 3, false, in.ConsumeIntegralInRange(0, 9) != 0);
        for (const char* v : {"contact_point", "position_i", "position_j"}) {
          dataset(c, v, in, m, 3, false, false);
        }
        dataset(c, "periodic", in, m, 1, true, false);
        dataset(c, "wall_mesh_id", in, m, 1, true, false);
        H5Gclose(c);
      }
      H5Gclose(g);
    }
    if (H5Iget_type(snaps) == H5I_GROUP) {
      H5Gclose(snaps);
    } else {
      H5Dclose(snaps);
    }
  }
  std::vector<std::uint8_t> image;
  if (H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0) {
    const ssize_t size = H5Fget_file_image(f, nullptr, 0);
    if (size > 0) {
      image.resize(static_cast<std::size_t>(size));
      if (H5Fget_file_image(f, image.data(), image.size()) != size) image.clear();
    }
  }
  H5Fclose(f);
  return image;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fingering::fuzz::ScratchFile scratch("snapshots.h5");
  static const bool once = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    // Every file open (one for writing, one for reading, per input) callocs libhdf5's metadata
    // cache (H5C_create; its hash table alone is 512 kB). Past the default free-list limits
    // libhdf5 frees it, ASan maps fresh pages for the next one, and the page faults of zeroing
    // them took most of the time per input (perf: memset in H5FL_reg_calloc and page faults,
    // ~60%). Unlimited free lists keep the block for the next input: 5.6 -> 1.2 ms of CPU an
    // input. Only libhdf5's reuse of its own blocks changes; our reader's memory is checked by
    // ASan on every input as before.
    H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
    return true;
  }();
  (void)once;
  FuzzedDataProvider in(data, size);
  const std::vector<std::uint8_t> image = file_image(in);
  const auto& path = scratch.write(image.data(), image.size());
  try {
    fingering::particles::Hdf5SnapshotReader reader(path);
    fingering::particles::Snapshot s;
    fingering::particles::Contacts c;
    while (reader.next(s, &c)) {
    }
  } catch (const fingering::InputError&) {
  }
  return 0;
}
