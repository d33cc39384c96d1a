// Puts mpsdem's styles into the host's style tables.
#pragma once

namespace LAMMPS_NS { class LAMMPS; }

namespace mpsdem {

// Called whenever the host (re)creates its style tables: at start-up and
// after every 'clear'.
void register_styles(LAMMPS_NS::LAMMPS *lmp);

// Names of the styles, for the launchers' -h.
const char *style_list();

}  // namespace mpsdem
