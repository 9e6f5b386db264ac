#include "debrisflow/core/rheology.hpp"

#include <stdexcept>

namespace debrisflow {

Rheology rheology_from_name(const std::string& name) {
    if (name == "newtonian") return Rheology::Newtonian;
    if (name == "bingham") return Rheology::Bingham;
    if (name == "herschel_bulkley") return Rheology::HerschelBulkley;
    if (name == "hbp") return Rheology::HBP;
    if (name == "modified_hbp") return Rheology::ModifiedHBP;
    throw std::invalid_argument("unknown rheology '" + name +
                                "' (expected newtonian, bingham, herschel_bulkley, hbp or modified_hbp)");
}

std::string rheology_name(Rheology law) {
    switch (law) {
        case Rheology::Newtonian: return "newtonian";
        case Rheology::Bingham: return "bingham";
        case Rheology::HerschelBulkley: return "herschel_bulkley";
        case Rheology::HBP: return "hbp";
        case Rheology::ModifiedHBP: return "modified_hbp";
    }
    return "newtonian";
}

}  // namespace debrisflow
