#pragma once
// GDAL's drivers registered once per process, errors routed to exceptions (private to terrain/).
#include <mutex>

#include <cpl_error.h>
#include <gdal.h>

namespace debrisflow {

inline void ensure_gdal() {
    static std::once_flag once;
    std::call_once(once, [] {
        GDALAllRegister();
        CPLSetErrorHandler(CPLQuietErrorHandler);  // errors are reported through exceptions
    });
}

}  // namespace debrisflow
