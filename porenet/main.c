/* porenet command line:
 *   porenet perm PACKFILE [options]   permeability of a pack (last line kx=.. ky=..)
 *   porenet gen KIND [options]        write a pack: triangular, square, random
 *   porenet demo [options]            random pack -> permeability -> HDF5
 * Every parameter is a PETSc option; -help lists them; an option that
 * nothing used (a typo) is an error. */
#include <string.h>

#include "options_check.h"
#include "porenet.h"

static const char help[] = "porenet: pore network of a 2D disk pack, brine flow by PETSc KSP.\n"
                           "usage: porenet perm PACKFILE [options] | porenet gen triangular|square|random [options] | porenet demo [options]\n";

static PetscErrorCode generate(const char *kind, PnPack *pack, char *out, size_t outlen)
{
  PetscBool tri, sq, rnd, set;
  double    radius = 1e-4, gap = 1e-5, rmin = 5e-5, rmax = 1e-4, phi = 0.8;
  PetscInt  rows = 10, cols = 10, n = 2000, seed = 1;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(kind, "triangular", &tri));
  PetscCall(PetscStrcmp(kind, "square", &sq));
  PetscCall(PetscStrcmp(kind, "random", &rnd));
  PetscCheck(tri || sq || rnd, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "unknown pack kind '%s' (expected triangular, square or random)", kind);
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Pack generator", NULL);
  if (tri || sq) {
    PetscCall(PetscOptionsReal("-gen_radius", "Lattice: disk radius (m)", NULL, radius, &radius, NULL));
    PetscCall(PetscOptionsReal("-gen_gap", "Lattice: surface gap between neighbours (m)", NULL, gap, &gap, NULL));
    PetscCall(PetscOptionsInt("-gen_rows", "Lattice: rows", NULL, rows, &rows, NULL));
    PetscCall(PetscOptionsInt("-gen_cols", "Lattice: disks per row", NULL, cols, &cols, NULL));
  } else {
    PetscCall(PetscOptionsInt("-gen_n", "Random: number of disks", NULL, n, &n, NULL));
    PetscCall(PetscOptionsReal("-gen_rmin", "Random: smallest radius (m)", NULL, rmin, &rmin, NULL));
    PetscCall(PetscOptionsReal("-gen_rmax", "Random: largest radius (m)", NULL, rmax, &rmax, NULL));
    PetscCall(PetscOptionsReal("-gen_phi", "Random: packing fraction (< 0.84)", NULL, phi, &phi, NULL));
    PetscCall(PetscOptionsInt("-gen_seed", "Random: seed of the GSL generator", NULL, seed, &seed, NULL));
  }
  PetscCall(PetscOptionsString("-gen_out", "Pack file to write", NULL, out, out, outlen, &set));
  PetscOptionsEnd();
  if (tri) PetscCall(PnPackTriangular(radius, gap, rows, cols, pack));
  else if (sq) PetscCall(PnPackSquare(radius, gap, rows, cols, pack));
  else PetscCall(PnPackRandom(n, rmin, rmax, phi, (unsigned long)seed, 0.02, pack));
  PetscFunctionReturn(0);
}

static PetscErrorCode permeability(PnPack *pack, const char *source, const char *h5out)
{
  PnNetwork     net;
  double        kx, ky, t0, t1;
  PetscInt      npore, nthroat, its;
  PetscBool     helped;
  PetscLogDouble w0, w1;

  PetscFunctionBeginUser;
  PetscCall(PnNetworkCreate(&net));
  PetscCall(PnNetworkSetDisks(net, pack->n, pack->disk));
  if (pack->has_box) PetscCall(PnNetworkSetBox(net, pack->box));
  PetscCall(PnNetworkSetFromOptions(net));
  PetscCall(PetscOptionsHasHelp(NULL, &helped));
  if (helped) {
    PetscCall(PnNetworkDestroy(&net));
    PetscFunctionReturn(0);
  }
  PetscCall(PnCheckUnusedOptions(PETSC_FALSE));
  PetscCall(PetscTime(&w0));
  PetscCall(PnNetworkSetUp(net));
  PetscCall(PetscTime(&w1));
  t0 = w1 - w0;
  PetscCall(PnNetworkGetSizes(net, &npore, &nthroat));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "pack: %s, %" PetscInt_FMT " disks\n", source, pack->n));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "network: %" PetscInt_FMT " pores, %" PetscInt_FMT " throats (built in %.3f s)\n", npore, nthroat, t0));
  PetscCall(PetscTime(&w0));
  PetscCall(PnNetworkPermeability(net, &kx, &ky));
  PetscCall(PetscTime(&w1));
  t1 = w1 - w0;
  PetscCall(PnNetworkGetSolveInfo(net, &its, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "steady solves: 2 in %.3f s (%" PetscInt_FMT " KSP iterations in the last)\n", t1, its));
  if (h5out && h5out[0]) {
    /* the file shows the y-flow field: unit drop from ymin to ymax */
    PetscCall(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_NOFLOW, 0));
    PetscCall(PnNetworkSetBoundary(net, PN_SIDE_XMAX, PN_BC_NOFLOW, 0));
    PetscCall(PnNetworkSetBoundary(net, PN_SIDE_YMIN, PN_BC_PRESSURE, 1.0));
    PetscCall(PnNetworkSetBoundary(net, PN_SIDE_YMAX, PN_BC_PRESSURE, 0.0));
    PetscCall(PnNetworkSolveSteady(net));
    PetscCall(PnNetworkWriteHDF5(net, h5out));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "wrote %s (open the .xmf beside it in ParaView); pressures: unit drop across y\n", h5out));
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "kx=%.10g ky=%.10g\n", kx, ky));
  PetscCall(PnNetworkDestroy(&net));
  PetscFunctionReturn(0);
}

static PetscErrorCode run(const char *command, const char *arg)
{
  PnPack    pack = {0};
  char      out[PETSC_MAX_PATH_LEN] = "", h5[PETSC_MAX_PATH_LEN] = "";
  PetscBool is_perm, is_gen, is_demo, helped;

  PetscFunctionBeginUser;
  {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
    PetscCheck(size == 1, PETSC_COMM_SELF, PETSC_ERR_SUP, "porenet runs on one MPI rank (it was started on %d); run it without mpirun", size);
  }
  PetscCall(PetscStrcmp(command, "perm", &is_perm));
  PetscCall(PetscStrcmp(command, "gen", &is_gen));
  PetscCall(PetscStrcmp(command, "demo", &is_demo));
  PetscCheck(is_perm || is_gen || is_demo, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "unknown command '%s' (expected perm, gen or demo)", command);
  if (is_perm) {
    PetscCheck(arg, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "usage: porenet perm PACKFILE [options]");
    PetscOptionsBegin(PETSC_COMM_SELF, NULL, "porenet perm", NULL);
    PetscCall(PetscOptionsString("-porenet_out", "HDF5 file to write the network to (none by default)", NULL, h5, h5, sizeof(h5), NULL));
    PetscOptionsEnd();
    PetscCall(PnPackRead(arg, &pack));
    PetscCall(permeability(&pack, arg, h5));
  } else if (is_gen) {
    PetscCheck(arg, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "usage: porenet gen triangular|square|random -gen_out FILE [options]");
    PetscCall(generate(arg, &pack, out, sizeof(out)));
    PetscCall(PetscOptionsHasHelp(NULL, &helped));
    if (!helped) {
      PetscCheck(out[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "porenet gen: give the output file with -gen_out FILE");
      PetscCall(PnCheckUnusedOptions(PETSC_FALSE));
      PetscCall(PnPackWrite(out, &pack, NULL));
      PetscCall(PetscPrintf(PETSC_COMM_SELF, "wrote %s: %" PetscInt_FMT " disks\n", out, pack.n));
    }
  } else {
    PetscCheck(!arg, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "porenet demo takes options only, got '%s'", arg);
    PetscCall(PetscStrncpy(h5, "porenet_demo.h5", sizeof(h5)));
    PetscOptionsBegin(PETSC_COMM_SELF, NULL, "porenet demo", NULL);
    PetscCall(PetscOptionsString("-porenet_out", "HDF5 file to write the network to", NULL, h5, h5, sizeof(h5), NULL));
    PetscOptionsEnd();
    PetscCall(generate("random", &pack, out, sizeof(out)));
    PetscCall(permeability(&pack, "built-in random pack (-gen_n, -gen_rmin, -gen_rmax, -gen_phi, -gen_seed)", h5));
  }
  PetscCall(PnPackFree(&pack));
  PetscCall(PnCheckUnusedOptions(PETSC_TRUE));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  /* Positional words go to us, options to PETSc. */
  const char    *command = argc > 1 && argv[1][0] != '-' ? argv[1] : NULL;
  const char    *arg     = command && argc > 2 && argv[2][0] != '-' ? argv[2] : NULL;
  int            skip    = (command ? 1 : 0) + (arg ? 1 : 0);
  int            pargc   = argc - skip;
  char         **pargv;
  PetscErrorCode ierr;

  pargv = (char **)malloc(sizeof(char *) * (size_t)(argc + 1));
  if (!pargv) return 1;
  pargv[0] = argv[0];
  for (int i = 1 + skip; i <= argc; i++) pargv[i - skip] = argv[i];
  ierr = PetscInitialize(&pargc, &pargv, NULL, help);
  if (ierr) return 1;
  if (!command) {
    PetscBool h;
    PetscCall(PetscOptionsHasHelp(NULL, &h));
    if (!h) {
      fprintf(stderr, "%s", help);
      PetscCall(PetscFinalize());
      free(pargv);
      return 2;
    }
    command = "demo";
  }
  /* Errors are reported once, as a message, not as a traceback. */
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = run(command, arg);
  if (ierr) {
    const char *text, *specific;
    PetscErrorMessage(ierr, &text, (char **)&specific);
    fprintf(stderr, "porenet: error: %s\n", specific && specific[0] ? specific : text);
  }
  PetscPopErrorHandler();
  PetscFinalize();
  free(pargv);
  return ierr ? 1 : 0;
}
