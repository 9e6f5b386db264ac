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
    vtkNew<vtkDoubleArray> origin;  // the shift to map coordinates, in the file itself
    origin->SetName("map_origin_m");
    origin->SetNumberOfComponents(3);
    origin->InsertNextTuple(map_origin.data());
    poly->GetFieldData()->AddArray(origin);

    // to memory, then to disk by the one atomic writer: VTK's own file output crashes when a
    // write fails (vtkXMLUnstructuredDataWriter::DeletePositionArrays on a full disk)
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetWriteToOutputString(true);
    w->SetInputData(poly);
    w->SetDataModeToBinary();
    w->SetCompressorTypeToZLib();
    if (w->Write() != 1) throw std::runtime_error(path + ": the VTK writer failed");
    write_file_atomic(path, w->GetOutputString());
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
               const std::string& static_file) {
    std::ostringstream s;
    s.precision(10);
    s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& [t, file] : entries) {
        s << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
        if (!static_file.empty()) s << "    <DataSet timestep=\"" << t << "\" part=\"1\" file=\"" << static_file << "\"/>\n";
    }
    s << "  </Collection>\n</VTKFile>\n";
    write_file_atomic(path, s.str());
}

}  // namespace debrisflow
