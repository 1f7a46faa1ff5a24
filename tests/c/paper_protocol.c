/* A small portable FMI 2.0 Co-Simulation importer of our own, to run the
 * paper's protocol against an FMU binary on every platform it is built for
 * (linux64 natively, win64 under wine, aarch64-linux under qemu) and compare
 * the figures digit by digit.
 *
 *   paper_protocol BINARY GUID
 *
 * Loads BINARY (dlopen, or LoadLibrary on Windows), instantiates it as
 * Co-Simulation with its default parameters (Table 1), applies 7 V on
 * [0, 10) s and [25, 35) s and 0 V else, steps to 50 s on a 10 ms grid and
 * prints for each cycle the peak force, temperature, stress and stroke, the
 * minimum martensite fraction and the temperature at the cycle start, each
 * in SI units with %.17g and as the bits of the double (hex), so two runs
 * can be compared exactly without trusting two printf implementations.
 * Exit status: 0 on success, 1 if a call or a check fails, 2 on a usage error.
 *
 * Before the run it does what some importers do (fmi4c; FreeLibrary and
 * LoadLibrary on Windows): it creates an idle instance, unloads the binary
 * (dlclose, FreeLibrary) and loads it again. The FMU keeps its library loaded
 * (crates/sma-instance/src/pin.rs), so the run's instance must get another handle than the
 * idle one, and the idle one must still answer through the new load, at the
 * ambient temperature (298.15 K) and untouched by the run; stderr says so.
 *
 * Only the FMI 2.0 types this program needs are declared (fmi2Functions.h
 * is not vendored); they follow fmi2TypesPlatform.h / fmi2FunctionTypes.h. */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library;
static library open_library(const char *path) { return LoadLibraryA(path); }
static int close_library(library lib) { return FreeLibrary(lib) != 0; }
static void *symbol(library lib, const char *name) {
    return (void *)(uintptr_t)GetProcAddress(lib, name);
}
#else
#include <dlfcn.h>
typedef void *library;
static library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static int close_library(library lib) { return dlclose(lib) == 0; }
static void *symbol(library lib, const char *name) { return dlsym(lib, name); }
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef int fmi2Status; /* fmi2OK = 0, fmi2Warning = 1, ... */
enum { fmi2ModelExchange = 0, fmi2CoSimulation = 1 };

typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, int, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                      fmi2Real);
typedef fmi2Status (*ComponentCall)(fmi2Component);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*RealAccess)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);

/* Value references from modelDescription/variables.toml. */
enum { VR_VOLTAGE = 1, VR_FORCE = 10, VR_STROKE = 11, VR_TEMPERATURE = 12, VR_STRESS = 13,
       VR_MARTENSITE = 15 };

/* The paper's protocol (crates/sma-model/src/protocol.rs, Protocol::default). */
#define VOLTAGE 7.0
#define ON_TIME 10.0
#define PERIOD 25.0
#define CYCLES 2
#define STOP_TIME 50.0
#define OUTPUT_STEP 0.01
#define GRID_STEPS 5000 /* STOP_TIME / OUTPUT_STEP */
#define AMBIENT 298.15  /* the start value of ambient_temperature (K) */

typedef struct {
    Instantiate instantiate;
    SetupExperiment setup_experiment;
    ComponentCall enter_init, exit_init, terminate;
    FreeInstance free_instance;
    RealAccess set_real, get_real;
    DoStep do_step;
} Api;

typedef struct {
    double peak_force, peak_temperature, peak_stress, peak_stroke, min_martensite, start_temperature;
    int seen;
} Cycle;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s] status %d %s: ", name ? name : "?", status, category ? category : "");
    va_start(args, message);
    vfprintf(stderr, message ? message : "", args);
    va_end(args);
    fputc('\n', stderr);
}

static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static int load_api(library lib, Api *api) {
    void *f[10];
    static const char *names[10] = {
        "fmi2Instantiate", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2FreeInstance",
        "fmi2SetReal", "fmi2GetReal", "fmi2DoStep", "fmi2GetVersion"};
    for (int i = 0; i < 10; i++) {
        f[i] = symbol(lib, names[i]);
        if (!f[i]) {
            fprintf(stderr, "paper_protocol: the binary does not export %s\n", names[i]);
            return 0;
        }
    }
    /* Casts between object and function pointers: what dlsym requires. */
    api->instantiate = (Instantiate)(uintptr_t)f[0];
    api->setup_experiment = (SetupExperiment)(uintptr_t)f[1];
    api->enter_init = (ComponentCall)(uintptr_t)f[2];
    api->exit_init = (ComponentCall)(uintptr_t)f[3];
    api->terminate = (ComponentCall)(uintptr_t)f[4];
    api->free_instance = (FreeInstance)(uintptr_t)f[5];
    api->set_real = (RealAccess)(uintptr_t)f[6];
    api->get_real = (RealAccess)(uintptr_t)f[7];
    api->do_step = (DoStep)(uintptr_t)f[8];
    return 1;
}

/* Protocol::voltage_at: the voltage applied on [t, next grid point). */
static double voltage_at(double t) {
    double k = floor(t / PERIOD);
    int on = k >= 0.0 && k < CYCLES && t - k * PERIOD < ON_TIME;
    return on ? VOLTAGE : 0.0;
}

/* Protocol::cycle_of. */
static int cycle_of(double t) {
    double k = floor(t / PERIOD);
    if (k < 0.0) k = 0.0;
    return k > CYCLES - 1 ? CYCLES - 1 : (int)k;
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Protocol::grid: multiples of the output step and the switch times, sorted,
 * near-duplicates dropped. Returns the number of points. */
static size_t grid(double *g) {
    size_t n = GRID_STEPS, m = 0, out = 0;
    for (size_t k = 0; k <= n; k++) {
        double t = (double)k * OUTPUT_STEP;
        g[m++] = t < STOP_TIME ? t : STOP_TIME;
    }
    for (int c = 0; c < CYCLES; c++) {
        double start = c * PERIOD, times[2] = {start, start + ON_TIME};
        for (int j = 0; j < 2; j++)
            if (times[j] > 0.0 && times[j] < STOP_TIME) g[m++] = times[j];
    }
    g[m++] = STOP_TIME;
    qsort(g, m, sizeof *g, compare);
    for (size_t i = 0; i < m; i++)
        if (out == 0 || fabs(g[i] - g[out - 1]) > 1e-9 * STOP_TIME) g[out++] = g[i];
    return out;
}

static void add_sample(Cycle *c, const double *v) {
    /* v: force, stroke, temperature, stress, martensite fraction. */
    if (!c->seen) {
        c->peak_force = c->peak_temperature = c->peak_stress = c->peak_stroke = -INFINITY;
        c->min_martensite = INFINITY;
        c->start_temperature = v[2];
        c->seen = 1;
    }
    c->peak_force = fmax(c->peak_force, v[0]);
    c->peak_stroke = fmax(c->peak_stroke, v[1]);
    c->peak_temperature = fmax(c->peak_temperature, v[2]);
    c->peak_stress = fmax(c->peak_stress, v[3]);
    c->min_martensite = fmin(c->min_martensite, v[4]);
}

static int check(fmi2Status status, const char *call, double t) {
    if (status <= 1) return 1;
    fprintf(stderr, "paper_protocol: %s returned status %d at t = %.17g s\n", call, status, t);
    return 0;
}

/* Steps the instance through the protocol, sampling at every grid point. */
static int run(const Api *api, fmi2Component c, Cycle *cycles) {
    static double g[GRID_STEPS + 2 * CYCLES + 2];
    static const fmi2ValueReference vrs[5] = {VR_FORCE, VR_STROKE, VR_TEMPERATURE, VR_STRESS,
                                              VR_MARTENSITE};
    const fmi2ValueReference vr_voltage = VR_VOLTAGE;
    size_t n = grid(g);
    for (size_t i = 0; i < n; i++) {
        double t = g[i], u = voltage_at(t), v[5];
        if (i > 0 && !check(api->do_step(c, g[i - 1], t - g[i - 1], 1), "fmi2DoStep", t)) return 0;
        if (!check(api->set_real(c, &vr_voltage, 1, &u), "fmi2SetReal", t)) return 0;
        if (!check(api->get_real(c, vrs, 5, v), "fmi2GetReal", t)) return 0;
        add_sample(&cycles[cycle_of(t)], v);
    }
    return 1;
}

static uint64_t bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static void print_figure(int cycle, const char *name, double x) {
    printf("cycle %d %-22s %.17g 0x%016llx\n", cycle, name, x, (unsigned long long)bits(x));
}

static void print_cycles(const Cycle *cycles) {
    for (int k = 0; k < CYCLES; k++) {
        const Cycle *c = &cycles[k];
        print_figure(k + 1, "peak_force_N", c->peak_force);
        print_figure(k + 1, "peak_temperature_K", c->peak_temperature);
        print_figure(k + 1, "peak_stress_Pa", c->peak_stress);
        print_figure(k + 1, "peak_stroke_m", c->peak_stroke);
        print_figure(k + 1, "min_martensite_fraction", c->min_martensite);
        print_figure(k + 1, "start_temperature_K", c->start_temperature);
    }
}

/* An instance initialized at t = 0 and left idle; NULL if a call fails. */
static fmi2Component idle_instance(const Api *api, const char *guid) {
    fmi2Component c = api->instantiate("idle", fmi2CoSimulation, guid, "", &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "paper_protocol: fmi2Instantiate (idle) returned NULL\n");
        return NULL;
    }
    if (check(api->setup_experiment(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment", 0.0) &&
        check(api->enter_init(c), "fmi2EnterInitializationMode", 0.0) &&
        check(api->exit_init(c), "fmi2ExitInitializationMode", 0.0))
        return c;
    api->free_instance(c);
    return NULL;
}

/* The idle instance, reached through the reloaded library: still there, at
 * the ambient temperature. */
static int check_idle(const Api *api, fmi2Component idle) {
    const fmi2ValueReference vr = VR_TEMPERATURE;
    double t = 0.0;
    fmi2Status s = api->get_real(idle, &vr, 1, &t);
    if (s != 0) {
        fprintf(stderr, "paper_protocol: the idle instance is gone after the reload (fmi2GetReal: "
                        "status %d): the library was unloaded\n", s);
        return 0;
    }
    if (t != AMBIENT) {
        fprintf(stderr, "paper_protocol: the idle instance is at %.17g K, not %.17g K\n", t,
                AMBIENT);
        return 0;
    }
    return 1;
}

/* Instantiates, initializes at t = 0 with 7 V, runs, terminates; the
 * instance must not be `idle` (created before the reload). */
static int simulate(const Api *api, const char *guid, fmi2Component idle, Cycle *cycles) {
    const fmi2ValueReference vr_voltage = VR_VOLTAGE;
    double u = voltage_at(0.0);
    int ok;
    fmi2Component c = api->instantiate("paper", fmi2CoSimulation, guid, "", &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "paper_protocol: fmi2Instantiate returned NULL\n");
        return 0;
    }
    fprintf(stderr, "paper_protocol: reload: idle instance %p from the first load, %p after it\n",
            idle, c);
    if (c == idle) {
        fprintf(stderr, "paper_protocol: the reloaded library handed out the idle instance's "
                        "handle again\n");
        return 0;
    }
    ok = check(api->setup_experiment(c, 0, 0.0, 0.0, 1, STOP_TIME), "fmi2SetupExperiment", 0.0) &&
         check(api->enter_init(c), "fmi2EnterInitializationMode", 0.0) &&
         check(api->set_real(c, &vr_voltage, 1, &u), "fmi2SetReal", 0.0) &&
         check(api->exit_init(c), "fmi2ExitInitializationMode", 0.0) && run(api, c, cycles) &&
         check(api->terminate(c), "fmi2Terminate", STOP_TIME);
    api->free_instance(c);
    return ok;
}

int main(int argc, char **argv) {
    Api api;
    Cycle cycles[CYCLES] = {{0}};
    library lib;
    fmi2Component idle;
    if (argc != 3) {
        fprintf(stderr, "usage: %s BINARY GUID\n", argv[0]);
        return 2;
    }
    lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "paper_protocol: cannot load %s\n", argv[1]);
        return 1;
    }
    if (!load_api(lib, &api) || !(idle = idle_instance(&api, argv[2]))) return 1;
    /* Unloaded and loaded again, the idle instance left as it is. */
    if (!close_library(lib)) {
        fprintf(stderr, "paper_protocol: cannot unload %s\n", argv[1]);
        return 1;
    }
    lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "paper_protocol: cannot load %s again\n", argv[1]);
        return 1;
    }
    if (!load_api(lib, &api) || !simulate(&api, argv[2], idle, cycles) || !check_idle(&api, idle))
        return 1;
    fprintf(stderr, "paper_protocol: reload: the idle instance still at %.10g K after the run\n",
            AMBIENT);
    api.free_instance(idle);
    print_cycles(cycles);
    return 0;
}
