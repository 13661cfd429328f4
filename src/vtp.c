/* vtp.c — frames for ParaView: VTK XML PolyData (.vtp), one file a
 * frame, and the .pvd collection that names them with their times.
 * ASCII and %.17g like frames.xyz, so that a frame reads with any XML
 * parser and holds the same numbers. A frame's points are the grain
 * centres with their radius, velocity, angular velocity and contact count;
 * its cells are one vertex a grain (so that ParaView draws the points)
 * and one line a grain-grain contact, whose normal force is the cell data
 * (0 on the vertices). Contacts with walls are counted, not drawn. */
#include "config.h"
#include <errno.h>
#include <inttypes.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "output_internal.h"

static int vtp_status(FILE *fp)
{
    return ferror(fp) ? sand_error(SAND_EIO, "write failed: %s", strerror(errno ? errno : EIO)) : SAND_OK;
}

/* The run in a comment: the run id and seed only (a scene's name could
 * hold "--", which ends an XML comment). */
static void vtp_comment(FILE *fp, const sand_output_info *info)
{
    fprintf(fp, "<!-- sand %s, run %s, seed %" PRIu64 "; cgs units: cm, cm/s, rad/s, dyn, s -->\n",
            sand_version(), info->run ? info->run : "-", info->seed);
}

static void vtp_array_open(FILE *fp, const char *type, const char *name, int ncomp)
{
    fprintf(fp, "        <DataArray type=\"%s\" Name=\"%s\"", type, name);
    if (ncomp > 1) fprintf(fp, " NumberOfComponents=\"%d\"", ncomp);
    fputs(" format=\"ascii\">\n", fp);
}

static void vtp_vectors(FILE *fp, const sand_sim *sim, size_t n, size_t off)
{
    for (size_t k = 0; k < n; k++) {
        const double *v = (const double *)((const char *)sand_sim_grain(sim, k) + off);
        fprintf(fp, "%.17g %.17g %.17g\n", v[0], v[1], v[2]);
    }
}

int sand_vtp_write(FILE *fp, const sand_output_info *info, const sand_sim *sim)
{
    size_t n = sand_sim_grain_count(sim), nc = sand_sim_contact_count(sim), nl = 0;
    long *count = calloc(n ? n : 1, sizeof *count);
    if (!count) return sand_error(SAND_ENOMEM, "out of memory (a ParaView frame)");
    for (size_t k = 0; k < nc; k++) {
        const sand_contact *c = sand_sim_contact(sim, k);
        count[c->i]++;
        if (!c->j_is_wall) {
            count[c->j]++;
            nl++;
        }
    }
    fputs("<?xml version=\"1.0\"?>\n", fp);
    vtp_comment(fp, info);
    fputs("<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n", fp);
    fprintf(fp, "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                "format=\"ascii\">%.17g</DataArray>\n    </FieldData>\n", sand_sim_time(sim));
    fprintf(fp, "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"%zu\" "
                "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n, n, nl);
    fputs("      <PointData Scalars=\"radius_cm\" Vectors=\"velocity_cm_s\">\n", fp);
    vtp_array_open(fp, "Float64", "radius_cm", 1);
    for (size_t k = 0; k < n; k++) fprintf(fp, "%.17g\n", sand_sim_grain(sim, k)->r);
    fputs("        </DataArray>\n", fp);
    vtp_array_open(fp, "Float64", "velocity_cm_s", 3);
    vtp_vectors(fp, sim, n, offsetof(sand_grain, v));
    fputs("        </DataArray>\n", fp);
    vtp_array_open(fp, "Float64", "angular_velocity_rad_s", 3);
    vtp_vectors(fp, sim, n, offsetof(sand_grain, w));
    fputs("        </DataArray>\n", fp);
    vtp_array_open(fp, "Int32", "contacts", 1);
    for (size_t k = 0; k < n; k++) fprintf(fp, "%ld\n", count[k]);
    fputs("        </DataArray>\n      </PointData>\n", fp);
    free(count);
    fputs("      <CellData Scalars=\"normal_force_dyn\">\n", fp);
    vtp_array_open(fp, "Float64", "normal_force_dyn", 1);
    for (size_t k = 0; k < n; k++) fputs("0\n", fp);
    for (size_t k = 0; k < nc; k++) {
        const sand_contact *c = sand_sim_contact(sim, k);
        if (!c->j_is_wall) fprintf(fp, "%.17g\n", c->F_n);
    }
    fputs("        </DataArray>\n      </CellData>\n      <Points>\n", fp);
    vtp_array_open(fp, "Float64", "position_cm", 3);
    vtp_vectors(fp, sim, n, offsetof(sand_grain, x));
    fputs("        </DataArray>\n      </Points>\n      <Verts>\n", fp);
    vtp_array_open(fp, "Int64", "connectivity", 1);
    for (size_t k = 0; k < n; k++) fprintf(fp, "%zu\n", k);
    fputs("        </DataArray>\n", fp);
    vtp_array_open(fp, "Int64", "offsets", 1);
    for (size_t k = 0; k < n; k++) fprintf(fp, "%zu\n", k + 1);
    fputs("        </DataArray>\n      </Verts>\n      <Lines>\n", fp);
    vtp_array_open(fp, "Int64", "connectivity", 1);
    for (size_t k = 0; k < nc; k++) {
        const sand_contact *c = sand_sim_contact(sim, k);
        if (!c->j_is_wall) fprintf(fp, "%zu %zu\n", c->i, c->j);
    }
    fputs("        </DataArray>\n", fp);
    vtp_array_open(fp, "Int64", "offsets", 1);
    for (size_t k = 0; k < nl; k++) fprintf(fp, "%zu\n", 2 * (k + 1));
    fputs("        </DataArray>\n      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n", fp);
    return vtp_status(fp);
}

int sand_pvd_begin(FILE *fp, const sand_output_info *info)
{
    fputs("<?xml version=\"1.0\"?>\n", fp);
    vtp_comment(fp, info);
    fputs("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n", fp);
    return vtp_status(fp);
}

int sand_pvd_add(FILE *fp, double t, const char *file)
{
    fprintf(fp, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s\"/>\n", t, file);
    return vtp_status(fp);
}

int sand_pvd_end(FILE *fp)
{
    fputs("  </Collection>\n</VTKFile>\n", fp);
    return vtp_status(fp);
}
