// XDMF sidecar of a run file: one Polyvertex grid per snapshot in a temporal collection, with
// radius, species, index and velocity/angular velocity attributes, all pointing into the HDF5
// file, so ParaView (XDMF reader) opens the particle snapshots directly. Written through a
// temporary file renamed on success.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dem/io/run_file.hpp"

namespace dem {

std::string xdmf_path(const std::string& h5_path) {
  const std::string ext = ".h5";
  if (h5_path.size() > ext.size() && h5_path.compare(h5_path.size() - ext.size(), ext.size(), ext) == 0)
    return h5_path.substr(0, h5_path.size() - ext.size()) + ".xmf";
  return h5_path + ".xmf";
}

namespace {
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string item(const std::string& h5, const std::string& dataset, std::size_t n,
                 const char* type, int precision) {
  return "<DataItem Dimensions=\"" + std::to_string(n) + "\" NumberType=\"" + type +
         "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" +
         dataset + "</DataItem>";
}

std::string vector_attribute(const std::string& name, const std::string& h5,
                             const std::string& group, const char* (&components)[3],
                             std::size_t n) {
  std::string s = "      <Attribute Name=\"" + name +
                  "\" AttributeType=\"Vector\" Center=\"Node\">\n"
                  "        <DataItem ItemType=\"Function\" Function=\"JOIN($0, $1, $2)\" "
                  "Dimensions=\"" + std::to_string(n) + " 3\">\n";
  for (const char* c : components)
    s += "          " + item(h5, group + "/" + c, n, "Float", 8) + "\n";
  return s + "        </DataItem>\n      </Attribute>\n";
}
}  // namespace

void write_xdmf(const std::string& h5_file, const std::string& xmf_path,
                const std::string& h5_name_in_xmf) {
  const auto snapshots = list_snapshots(h5_file);
  const std::string h5 = xml_escape(h5_name_in_xmf);
  const std::string tmp = xmf_path + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o) throw RunFileError("cannot write " + tmp);
    o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& s : snapshots) {
      const std::size_t n = s.particles;
      char time[40];
      std::snprintf(time, sizeof time, "%.17g", s.time);
      o << "   <Grid Name=\"" << s.group.substr(s.group.rfind('/') + 1)
        << "\" GridType=\"Uniform\">\n"
        << "      <Time Value=\"" << time << "\"/>\n"
        << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\"/>\n"
        << "      <Geometry GeometryType=\"X_Y_Z\">\n";
      for (const char* c : {"x", "y", "z"})
        o << "        " << item(h5, s.group + "/" + c, n, "Float", 8) << "\n";
      o << "      </Geometry>\n";
      o << "      <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n        "
        << item(h5, s.group + "/radius", n, "Float", 8) << "\n      </Attribute>\n";
      o << "      <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\">\n        "
        << item(h5, s.group + "/species", n, "Int", 4) << "\n      </Attribute>\n";
      o << "      <Attribute Name=\"index\" AttributeType=\"Scalar\" Center=\"Node\">\n        "
        << item(h5, s.group + "/index", n, "Int", 8) << "\n      </Attribute>\n";
      const char* v[3] = {"vx", "vy", "vz"};
      const char* w[3] = {"wx", "wy", "wz"};
      o << vector_attribute("velocity", h5, s.group, v, n)
        << vector_attribute("angular_velocity", h5, s.group, w, n);
      o << "   </Grid>\n";
    }
    o << "  </Grid>\n </Domain>\n</Xdmf>\n";
    o.flush();
    if (!o) throw RunFileError("error while writing " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, xmf_path, ec);
  if (ec) throw RunFileError("cannot rename " + tmp + " to " + xmf_path + ": " + ec.message());
}

}  // namespace dem
