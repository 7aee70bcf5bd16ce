#include "dem/peers/export_lammps.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "dem/engine/species.hpp"
#include "dem/io/outputs.hpp"
#include "dem/peers/lammps_deck.hpp"
#include "dem/tumbler/run.hpp"
#include "dem/tumbler/scene.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {
// Complete or absent: written under a temporary name, then renamed.
void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

// The scratch folder of the settling run, removed however the export ends.
struct Scratch {
  fs::path dir;
  explicit Scratch(fs::path d) : dir(std::move(d)) { fs::create_directories(dir); }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// Our run driver's fill and settle, saved with --save-bed; the one step of rotation after it is
// thrown away with the scratch run file.
Particles settle_with_our_engine(const ExportLammpsOptions& o, const Case& c, const std::string& bed_out, std::ostream& log) {
  Scratch scratch(fs::path(o.out_dir) / (".export-settle-" + std::to_string(getpid())));
  RunOptions r;
  r.case_path = o.case_path;
  char dt[64];
  std::snprintf(dt, sizeof dt, "run.duration_s=%.17g", c.dt());
  r.overrides = {dt};
  r.output = (scratch.dir / "settle.h5").string();
  r.force = o.force;  // for bed_out, which claim_output checks is ours
  r.bed_out = bed_out;
  r.pictures = false;
  r.progress = o.progress;
  log << "export-lammps: filling and settling the bed with our engine (tumbler run " << o.case_path
      << " --save-bed " << bed_out << ", one step of rotation in " << scratch.dir.string() << ", then removed)\n";
  run_case(r, log);
  return read_bed_file(bed_out, c.density);
}
}  // namespace

ExportLammpsResult export_lammps(const ExportLammpsOptions& o, std::ostream& log) {
  if (o.out_dir.empty()) throw std::invalid_argument("--out-dir: required (the folder the deck is written to)");
  ExportLammpsResult r;
  r.c = load_case(o.case_path);
  const Case& c = r.c;
  refuse_unexportable(c, o.tolerance);
  // Every file is claimed before the settle, which can take a while.
  const std::vector<std::string> inputs{o.case_path, o.bed};
  claim_output_dir(o.out_dir, inputs);
  const fs::path dir(o.out_dir);
  const std::string bed_txt = (dir / "bed.txt").string();
  const struct {
    const char* name;
    const char* header;
  } files[] = {{"bed.data", kLammpsDataHeader}, {"contacts.lmp", kLammpsScriptHeader}, {"walls.lmp", kLammpsScriptHeader},
               {"tumbler.in", kLammpsScriptHeader}};
  for (const auto& f : files) claim_output({(dir / f.name).string(), OutputKind::text, f.header}, o.force, inputs);
  if (o.bed.empty()) claim_output({bed_txt, OutputKind::text, kBedHeader}, o.force, inputs);

  Particles bed;
  if (!o.bed.empty()) {
    bed = read_bed_file(o.bed, c.density);
    check_bed(bed, c, "--bed " + o.bed);
    r.bed_source = o.bed;
  } else {
    bed = settle_with_our_engine(o, c, bed_txt, log);
    r.bed_source = bed_txt + " (filled with seed " + std::to_string(c.seed) + " and settled by tumbler)";
    r.files.push_back(bed_txt);
  }
  // The rough wall exactly as our scene builds it.
  Particles wall;
  if (c.wall == WallKind::rough) {
    const Simulation sim = build_scene(c, bed);
    const Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.fixed(i)) wall.add_fixed(p.position(i), p.radius[i], {}, kWall);
  }
  for (std::size_t i = 0; i < bed.size(); ++i) (bed.species[i] == kLarge ? r.large : r.small) += 1;
  r.wall = wall.size();
  r.typing = type_bed(bed, wall.size(), c, o.tolerance);
  LammpsDeckInput in;
  in.c = &c;
  in.case_path = o.case_path;
  in.bed_source = r.bed_source;
  in.bed = &bed;
  in.wall = &wall;
  in.typing = &r.typing;
  const LammpsDeck deck = make_lammps_deck(in);
  r.stride = deck.stride;
  r.steps = deck.steps;
  const std::string* text[] = {&deck.data, &deck.contacts, &deck.walls, &deck.input};
  for (std::size_t k = 0; k < 4; ++k) {
    const std::string path = (dir / files[k].name).string();
    write_text(path, *text[k]);
    r.files.push_back(path);
  }
  return r;
}

}  // namespace dem
