#include "debrisflow/reporting/snapshots.hpp"

#include <filesystem>
#include <map>
#include <type_traits>
#include <sstream>
#include <stdexcept>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt32Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtkXMLPolyDataWriter.h>

#include "debrisflow/core/atomic_file.hpp"

namespace debrisflow {

namespace fs = std::filesystem;

namespace {

// A VTK array of the element type of a particle field.
template <class T> auto vtk_array_for() {
    if constexpr (std::is_same_v<T, Real>) return vtkSmartPointer<vtkFloatArray>::New();
    else if constexpr (std::is_same_v<T, Kind>) return vtkSmartPointer<vtkUnsignedCharArray>::New();
    else if constexpr (std::is_same_v<T, std::uint16_t>) return vtkSmartPointer<vtkUnsignedShortArray>::New();
    else return vtkSmartPointer<vtkTypeUInt32Array>::New();
}

// The shift to map coordinates into the file's field data; to memory, then to disk by the one
// atomic writer: VTK's own file output crashes when a write fails
// (vtkXMLUnstructuredDataWriter::DeletePositionArrays on a full disk).
void write_polydata(const std::string& path, vtkPolyData* poly, const std::array<double, 3>& map_origin) {
    vtkNew<vtkDoubleArray> origin;
    origin->SetName("map_origin_m");
    origin->SetNumberOfComponents(3);
    origin->InsertNextTuple(map_origin.data());
    poly->GetFieldData()->AddArray(origin);
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetWriteToOutputString(true);
    w->SetInputData(poly);
    w->SetDataModeToBinary();
    w->SetCompressorTypeToZLib();
    if (w->Write() != 1) throw std::runtime_error(path + ": the VTK writer failed");
    write_file_atomic(path, w->GetOutputString());
}

}  // namespace

void write_particles_vtp(const std::string& path, const ParticleSet& ps, const std::vector<NamedField>& outputs,
                         const std::array<double, 3>& map_origin) {
    const vtkIdType n = static_cast<vtkIdType>(ps.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(n);
    vtkNew<vtkPolyData> poly;
    std::map<std::string, vtkSmartPointer<vtkFloatArray>> vectors;  // by vector name
    // every particle field (ParticleSet::for_each_field): position as the points, other vectors
    // as 3-component arrays, the rest as scalars of their own type
    ps.for_each_field([&](const FieldInfo& f, const auto& a) {
        using T = std::decay_t<decltype(a[0])>;
        const bool position = f.vector && std::string(f.vector) == "position";
        if constexpr (std::is_same_v<T, Real>) {
            if (position) {
                for (vtkIdType i = 0; i < n; ++i) {
                    double q[3];
                    points->GetPoint(i, q);
                    q[f.component] = a[static_cast<std::size_t>(i)];
                    points->SetPoint(i, q);
                }
                return;
            }
            if (f.vector) {
                auto& v = vectors[f.vector];
                if (!v) {
                    v = vtkSmartPointer<vtkFloatArray>::New();
                    v->SetName(f.vector);
                    v->SetNumberOfComponents(3);
                    v->SetNumberOfTuples(n);
                    poly->GetPointData()->AddArray(v);
                }
                for (vtkIdType i = 0; i < n; ++i) v->SetComponent(i, f.component, a[static_cast<std::size_t>(i)]);
                return;
            }
        }
        auto arr = vtk_array_for<T>();
        arr->SetName(f.name);
        arr->SetNumberOfTuples(n);
        using V = decltype(arr->GetValue(0));
        for (vtkIdType i = 0; i < n; ++i) arr->SetValue(i, static_cast<V>(a[static_cast<std::size_t>(i)]));
        poly->GetPointData()->AddArray(arr);
    });
    for (const NamedField& o : outputs) {
        vtkNew<vtkFloatArray> arr;
        arr->SetName(o.name.c_str());
        arr->SetNumberOfTuples(n);
        for (vtkIdType i = 0; i < n; ++i)
            arr->SetValue(i, static_cast<std::size_t>(i) < o.values->size() ? (*o.values)[static_cast<std::size_t>(i)] : 0.0f);
        poly->GetPointData()->AddArray(arr);
    }
    vtkNew<vtkCellArray> verts;
    verts->AllocateExact(n, n);
    for (vtkIdType i = 0; i < n; ++i) verts->InsertNextCell(1, &i);
    poly->SetPoints(points);
    poly->SetVerts(verts);
    write_polydata(path, poly, map_origin);
}

void write_surface_vtp(const std::string& path, const ColumnGrid& cols, const ParticleSet& boundary,
                       const std::vector<std::string>& body_names) {
    const LocalFrame& f = cols.frame;
    // the top of each column: the ground, raised by any structure particle standing in it
    const std::size_t nc = static_cast<std::size_t>(cols.ni) * static_cast<std::size_t>(cols.nj);
    std::vector<double> top(cols.ground);
    std::vector<std::uint16_t> body(nc, 0);
    for (std::size_t i = 0; i < boundary.size(); ++i) {
        if (boundary.body[i] == 0) continue;
        int a = 0, b = 0;
        if (!cols.column_of(boundary.x[i] + f.ox, boundary.y[i] + f.oy, a, b) || !cols.inside(a, b)) continue;
        const std::size_t k = cols.index(a, b);
        const double z = boundary.z[i] + f.oz;
        if (z > top[k]) {
            top[k] = z;
            body[k] = boundary.body[i];
        }
    }
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    vtkNew<vtkFloatArray> elevation;
    elevation->SetName("elevation_m");
    vtkNew<vtkUnsignedShortArray> body_id;
    body_id->SetName("body");
    std::vector<vtkIdType> id(nc, -1);
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            const std::size_t k = cols.index(a, b);
            if (!cols.inside(a, b)) continue;
            id[k] = points->InsertNextPoint(cols.map_x(a) - f.ox, cols.map_y(b) - f.oy, top[k] - f.oz);
            elevation->InsertNextValue(static_cast<float>(top[k]));
            body_id->InsertNextValue(body[k]);
        }
    vtkNew<vtkCellArray> quads;
    for (int b = 0; b + 1 < cols.nj; ++b)
        for (int a = 0; a + 1 < cols.ni; ++a) {
            const vtkIdType q[4] = {id[cols.index(a, b)], id[cols.index(a + 1, b)], id[cols.index(a + 1, b + 1)],
                                    id[cols.index(a, b + 1)]};
            if (q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[3] >= 0) quads->InsertNextCell(4, q);
        }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetPolys(quads);
    poly->GetPointData()->AddArray(elevation);
    poly->GetPointData()->AddArray(body_id);
    vtkNew<vtkStringArray> names;
    names->SetName("body_names");
    for (const auto& n : body_names) names->InsertNextValue(n);
    poly->GetFieldData()->AddArray(names);
    write_polydata(path, poly, {f.ox, f.oy, f.oz});
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
               const std::vector<std::string>& static_files) {
    std::ostringstream s;
    s.precision(10);
    s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& [t, file] : entries) {
        s << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
        for (std::size_t k = 0; k < static_files.size(); ++k)
            s << "    <DataSet timestep=\"" << t << "\" part=\"" << k + 1 << "\" file=\"" << static_files[k] << "\"/>\n";
    }
    s << "  </Collection>\n</VTKFile>\n";
    write_file_atomic(path, s.str());
}

}  // namespace debrisflow
