#include "io/vtk_writer.hpp"

#include <cmath>

#ifdef IBD_HAVE_VTK
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkStructuredGrid.h>
#include <vtkXMLMultiBlockDataWriter.h>
#include <vtkXMLStructuredGridWriter.h>
#endif

namespace ibd::io {

bool vtk_available() {
#ifdef IBD_HAVE_VTK
    return true;
#else
    return false;
#endif
}

#ifdef IBD_HAVE_VTK
namespace {
vtkSmartPointer<vtkStructuredGrid> make_grid(const FieldBlock& b) {
    const Metric& m = b.solver->metric();
    const int n = m.n();
    const double h = m.h();
    auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
    grid->SetDimensions(n + 1, n + 1, n + 1);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();  // float32 would misplace small particles by ~1e-5 radii
    points->SetNumberOfPoints(static_cast<vtkIdType>(n + 1) * (n + 1) * (n + 1));
    // VTK orders points x fastest; our cells are x slowest, so i is the VTK z-like index.
    vtkIdType id = 0;
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                Vec3 x = map_to_body(m.unit_shape(), {-1 + i * h, -1 + j * h, -1 + k * h});
                for (double& v : x) v *= b.solver->scale();
                const Vec3 r = rotate(b.placement.quaternion, x);
                points->SetPoint(id++, b.placement.position[0] + r[0],
                                 b.placement.position[1] + r[1], b.placement.position[2] + r[2]);
            }
    grid->SetPoints(points);
    vtkNew<vtkDoubleArray> temp;
    temp->SetName("temperature");
    temp->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
    id = 0;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                temp->SetValue(id++, b.solver->value((static_cast<std::size_t>(i) * n + j) * n + k));
    grid->GetCellData()->AddArray(temp);
    grid->GetCellData()->SetActiveScalars("temperature");
    return grid;
}
}  // namespace
#endif

bool write_fields(const std::string& path, const std::vector<FieldBlock>& blocks, std::string& error) {
#ifdef IBD_HAVE_VTK
    if (blocks.size() == 1) {
        vtkNew<vtkXMLStructuredGridWriter> w;
        w->SetFileName(path.c_str());
        w->SetInputData(make_grid(blocks[0]));
        w->SetDataModeToBinary();
        // Write() returns 1 even when the file cannot be opened; the error code tells.
        if (w->Write() != 1 || w->GetErrorCode() != 0) {
            error = "cannot write VTK file " + path;
            return false;
        }
        return true;
    }
    vtkNew<vtkMultiBlockDataSet> mb;
    mb->SetNumberOfBlocks(static_cast<unsigned>(blocks.size()));
    for (std::size_t i = 0; i < blocks.size(); ++i) mb->SetBlock(static_cast<unsigned>(i), make_grid(blocks[i]));
    vtkNew<vtkXMLMultiBlockDataWriter> w;
    w->SetFileName(path.c_str());
    w->SetInputData(mb);
    w->SetDataModeToBinary();
    if (w->Write() != 1 || w->GetErrorCode() != 0) {
        error = "cannot write VTK file " + path;
        return false;
    }
    return true;
#else
    (void)path;
    (void)blocks;
    error = "built without VTK (IBD_WITH_VTK=OFF)";
    return false;
#endif
}

}  // namespace ibd::io
