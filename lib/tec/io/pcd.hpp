#pragma once
// PCD files, read and written through PCL in a module loaded on first use (tec-pcd.so, found
// beside the installed tools or in the build tree; TEC_PLUGIN_DIR overrides: io/plugin.hpp),
// so that tools which never meet a PCD file do not load PCL.
#include <string>

#include "tec/io/cloud.hpp"

namespace tec::io {

// Inside the module: a named PCD file to a cloud (points without depth of an organised cloud
// dropped, not yet validated), and a cloud to a named file.
Cloud load_pcd(const std::string& file, const std::string& name);
void save_pcd(const std::string& path, const Cloud& c, bool ascii, bool double_fields);

}  // namespace tec::io
