/* A small portable FMI Co-Simulation importer of our own, to run the
 * paper's protocol against an FMU binary on every platform it is built for
 * (linux64 natively, win64 under wine, aarch64-linux under qemu) and compare
 * the figures digit by digit. One file, two importers: FMI 2.0 (default) or,
 * built with -DFMI_VERSION=3, FMI 3.0; the version-specific calls are the
 * thin shim below (the types, load_api, instantiate, initialize, set_reals,
 * get_reals, do_step), the rest is the same, and so is what it prints: the
 * 2.0 and the 3.0 binary of one platform give byte-identical stdout.
 *
 *   paper_protocol BINARY TOKEN
 *
 * TOKEN: the GUID (2.0) or the instantiationToken (3.0) of the
 * modelDescription.xml. Loads BINARY (dlopen, or LoadLibrary on Windows),
 * instantiates it as Co-Simulation (3.0: no event mode, no early return, no
 * intermediate variables) with its default parameters (Table 1), applies
 * 7 V on [0, 10) s and [25, 35) s and 0 V else, steps to 50 s on a 10 ms
 * grid (3.0: each step must end where asked, not early) and prints for each
 * cycle the peak force, temperature, stress and stroke, the minimum
 * martensite fraction and the temperature at the cycle start, each in SI
 * units with %.17g and as the bits of the double (hex), so two runs can be
 * compared exactly without trusting two printf implementations.
 * Exit status: 0 on success, 1 if a call or a check fails, 2 on a usage error.
 *
 * Before the run it does what some importers do (fmi4c; FreeLibrary and
 * LoadLibrary on Windows): it creates an idle instance, unloads the binary
 * (dlclose, FreeLibrary) and loads it again. The FMU keeps its library loaded
 * (crates/sma-instance/src/pin.rs), so the run's instance must get another handle than the
 * idle one, and the idle one must still answer through the new load, at the
 * ambient temperature (298.15 K) and untouched by the run; stderr says so.
 *
 * Only the FMI types this program needs are declared (fmi2Functions.h and
 * fmi3Functions.h are not vendored); they follow fmi2TypesPlatform.h /
 * fmi2FunctionTypes.h and fmi3PlatformTypes.h / fmi3FunctionTypes.h. */
#ifndef FMI_VERSION
#define FMI_VERSION 2
#endif
#if FMI_VERSION != 2 && FMI_VERSION != 3
#error "FMI_VERSION must be 2 or 3"
#endif

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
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

/* ---- The shim: all that differs between the FMI 2.0 and the 3.0 importer. */

typedef void *Instance; /* fmi2Component, fmi3Instance */
typedef int Status;     /* fmi2Status, fmi3Status: OK = 0, Warning = 1, Discard = 2, ... */

/* The functions load_api looks up, in function_names' order; F_SETUP is 2.0's. */
enum { F_INSTANTIATE, F_ENTER_INIT, F_EXIT_INIT, F_TERMINATE, F_FREE, F_SET, F_GET, F_DO_STEP,
       F_VERSION, F_SETUP };

#if FMI_VERSION == 2
typedef unsigned int ValueReference; /* fmi2ValueReference */
typedef int fmi2Boolean;
typedef const char *fmi2String;
enum { fmi2ModelExchange = 0, fmi2CoSimulation = 1 };

typedef struct {
    void (*logger)(void *, fmi2String, Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef Instance (*InstantiateFn)(fmi2String, int, fmi2String, fmi2String,
                                  const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef Status (*SetupExperimentFn)(Instance, fmi2Boolean, double, double, fmi2Boolean, double);
typedef Status (*EnterInitFn)(Instance);
typedef Status (*SetRealsFn)(Instance, const ValueReference *, size_t, const double *);
typedef Status (*GetRealsFn)(Instance, const ValueReference *, size_t, double *);
typedef Status (*DoStepFn)(Instance, double, double, fmi2Boolean);

static const char *const function_names[] = {
    "fmi2Instantiate", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode",
    "fmi2Terminate", "fmi2FreeInstance", "fmi2SetReal", "fmi2GetReal", "fmi2DoStep",
    "fmi2GetVersion", "fmi2SetupExperiment"};
#define VERSION_PREFIX "2."
#else
typedef uint32_t ValueReference; /* fmi3ValueReference */
typedef bool fmi3Boolean;
typedef const char *fmi3String;

typedef void (*LogMessageFn)(void *, Status, fmi3String, fmi3String);
typedef void (*IntermediateUpdateFn)(void *, double, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                     fmi3Boolean, fmi3Boolean *, double *);
/* name, token, resourcePath, visible, loggingOn, eventModeUsed, earlyReturnAllowed,
 * requiredIntermediateVariables[n], instanceEnvironment, logMessage, intermediateUpdate */
typedef Instance (*InstantiateFn)(fmi3String, fmi3String, fmi3String, fmi3Boolean,
                                  fmi3Boolean, fmi3Boolean, fmi3Boolean, const ValueReference *,
                                  size_t, void *, LogMessageFn, IntermediateUpdateFn);
/* toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime */
typedef Status (*EnterInitFn)(Instance, fmi3Boolean, double, double, fmi3Boolean, double);
typedef Status (*SetRealsFn)(Instance, const ValueReference *, size_t, const double *, size_t);
typedef Status (*GetRealsFn)(Instance, const ValueReference *, size_t, double *, size_t);
/* t, h, noSetFMUStatePriorToCurrentPoint, then out: eventHandlingNeeded,
 * terminateSimulation, earlyReturn, lastSuccessfulTime */
typedef Status (*DoStepFn)(Instance, double, double, fmi3Boolean, fmi3Boolean *,
                           fmi3Boolean *, fmi3Boolean *, double *);

static const char *const function_names[] = {
    "fmi3InstantiateCoSimulation", "fmi3EnterInitializationMode", "fmi3ExitInitializationMode",
    "fmi3Terminate", "fmi3FreeInstance", "fmi3SetFloat64", "fmi3GetFloat64", "fmi3DoStep",
    "fmi3GetVersion"};
#define VERSION_PREFIX "3."
#endif
typedef Status (*InstanceCallFn)(Instance);
typedef void (*FreeInstanceFn)(Instance);
typedef const char *(*GetVersionFn)(void);
#define N_FUNCTIONS (sizeof function_names / sizeof *function_names)

typedef struct {
    InstantiateFn instantiate;
#if FMI_VERSION == 2
    SetupExperimentFn setup_experiment;
#endif
    EnterInitFn enter_init;
    InstanceCallFn exit_init, terminate;
    FreeInstanceFn free_instance;
    SetRealsFn set_reals;
    GetRealsFn get_reals;
    DoStepFn do_step;
} Api;

static int check(Status status, const char *call, double t) {
    if (status <= 1) return 1;
    fprintf(stderr, "paper_protocol: %s returned status %d at t = %.17g s\n", call, status, t);
    return 0;
}

#if FMI_VERSION == 2
static void logger(void *env, fmi2String name, Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s] status %d %s: ", name ? name : "?", status, category ? category : "");
    va_start(args, message);
    vfprintf(stderr, message ? message : "", args);
    va_end(args);
    fputc('\n', stderr);
}

static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
#else
/* The instanceEnvironment is the instance's name (instantiate). */
static void log_message(void *env, Status status, fmi3String category, fmi3String message) {
    fprintf(stderr, "[%s] status %d %s: %s\n", env ? (const char *)env : "?", status,
            category ? category : "", message ? message : "");
}
#endif

static int load_api(library lib, Api *api) {
    void *f[N_FUNCTIONS];
    const char *version;
    for (size_t i = 0; i < N_FUNCTIONS; i++) {
        f[i] = symbol(lib, function_names[i]);
        if (!f[i]) {
            fprintf(stderr, "paper_protocol: the binary does not export %s\n", function_names[i]);
            return 0;
        }
    }
    /* Casts between object and function pointers: what dlsym requires. */
    api->instantiate = (InstantiateFn)(uintptr_t)f[F_INSTANTIATE];
#if FMI_VERSION == 2
    api->setup_experiment = (SetupExperimentFn)(uintptr_t)f[F_SETUP];
#endif
    api->enter_init = (EnterInitFn)(uintptr_t)f[F_ENTER_INIT];
    api->exit_init = (InstanceCallFn)(uintptr_t)f[F_EXIT_INIT];
    api->terminate = (InstanceCallFn)(uintptr_t)f[F_TERMINATE];
    api->free_instance = (FreeInstanceFn)(uintptr_t)f[F_FREE];
    api->set_reals = (SetRealsFn)(uintptr_t)f[F_SET];
    api->get_reals = (GetRealsFn)(uintptr_t)f[F_GET];
    api->do_step = (DoStepFn)(uintptr_t)f[F_DO_STEP];
    version = ((GetVersionFn)(uintptr_t)f[F_VERSION])();
    if (!version || strncmp(version, VERSION_PREFIX, strlen(VERSION_PREFIX)) != 0) {
        fprintf(stderr, "paper_protocol: %s says \"%s\", this importer is FMI %d\n",
                function_names[F_VERSION], version ? version : "(null)", FMI_VERSION);
        return 0;
    }
    return 1;
}

/* A Co-Simulation instance named `name` (3.0: also its instanceEnvironment),
 * logging off; 3.0: no event mode, no early return, no intermediate variables. */
static Instance instantiate(const Api *api, char *name, const char *token) {
#if FMI_VERSION == 2
    return api->instantiate(name, fmi2CoSimulation, token, "", &callbacks, 0, 0);
#else
    return api->instantiate(name, token, NULL, false, false, false, false, NULL, 0, name,
                            log_message, NULL);
#endif
}

/* Into Initialization Mode at t = 0, no tolerance, the stop time if defined. */
static int initialize(const Api *api, Instance c, int stop_defined, double stop) {
#if FMI_VERSION == 2
    return check(api->setup_experiment(c, 0, 0.0, 0.0, stop_defined, stop), "fmi2SetupExperiment",
                 0.0) &&
           check(api->enter_init(c), function_names[F_ENTER_INIT], 0.0);
#else
    return check(api->enter_init(c, false, 0.0, 0.0, stop_defined != 0, stop),
                 function_names[F_ENTER_INIT], 0.0);
#endif
}

static Status set_reals(const Api *api, Instance c, const ValueReference *vr, size_t n,
                        const double *v) {
#if FMI_VERSION == 2
    return api->set_reals(c, vr, n, v);
#else
    return api->set_reals(c, vr, n, v, n);
#endif
}

static Status get_reals(const Api *api, Instance c, const ValueReference *vr, size_t n,
                        double *v) {
#if FMI_VERSION == 2
    return api->get_reals(c, vr, n, v);
#else
    return api->get_reals(c, vr, n, v, n);
#endif
}

/* One communication step from t to t + h; 3.0: it must end at t + h, not
 * early, with no event and no request to terminate (each out argument starts
 * at the value that fails, so one left unwritten is caught too). */
static int do_step(const Api *api, Instance c, double t, double h) {
#if FMI_VERSION == 2
    return check(api->do_step(c, t, h, 1), function_names[F_DO_STEP], t + h);
#else
    fmi3Boolean event = true, terminate = true, early = true;
    double last = NAN;
    if (!check(api->do_step(c, t, h, true, &event, &terminate, &early, &last),
               function_names[F_DO_STEP], t + h))
        return 0;
    if (!early && !terminate && !event && last == t + h) return 1;
    fprintf(stderr, "paper_protocol: fmi3DoStep from t = %.17g s by %.17g s: earlyReturn %d, "
                    "terminateSimulation %d, eventHandlingNeeded %d, lastSuccessfulTime %.17g s "
                    "(expected 0, 0, 0, %.17g s)\n",
            t, h, early, terminate, event, last, t + h);
    return 0;
#endif
}

/* ---- The protocol, the same for both versions. */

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
    double peak_force, peak_temperature, peak_stress, peak_stroke, min_martensite, start_temperature;
    int seen;
} Cycle;

/* The instances' names (3.0: their instanceEnvironment too). */
static char idle_name[] = "idle", run_name[] = "paper";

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

/* Steps the instance through the protocol, sampling at every grid point. */
static int run(const Api *api, Instance c, Cycle *cycles) {
    static double g[GRID_STEPS + 2 * CYCLES + 2];
    static const ValueReference vrs[5] = {VR_FORCE, VR_STROKE, VR_TEMPERATURE, VR_STRESS,
                                          VR_MARTENSITE};
    const ValueReference vr_voltage = VR_VOLTAGE;
    size_t n = grid(g);
    for (size_t i = 0; i < n; i++) {
        double t = g[i], u = voltage_at(t), v[5];
        if (i > 0 && !do_step(api, c, g[i - 1], t - g[i - 1])) return 0;
        if (!check(set_reals(api, c, &vr_voltage, 1, &u), function_names[F_SET], t)) return 0;
        if (!check(get_reals(api, c, vrs, 5, v), function_names[F_GET], t)) return 0;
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
static Instance idle_instance(const Api *api, const char *token) {
    Instance c = instantiate(api, idle_name, token);
    if (!c) {
        fprintf(stderr, "paper_protocol: %s (idle) returned NULL\n", function_names[F_INSTANTIATE]);
        return NULL;
    }
    if (initialize(api, c, 0, 0.0) && check(api->exit_init(c), function_names[F_EXIT_INIT], 0.0))
        return c;
    api->free_instance(c);
    return NULL;
}

/* The idle instance, reached through the reloaded library: still there, at
 * the ambient temperature. */
static int check_idle(const Api *api, Instance idle) {
    const ValueReference vr = VR_TEMPERATURE;
    double t = 0.0;
    Status s = get_reals(api, idle, &vr, 1, &t);
    if (s != 0) {
        fprintf(stderr, "paper_protocol: the idle instance is gone after the reload (%s: "
                        "status %d): the library was unloaded\n", function_names[F_GET], s);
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
static int simulate(const Api *api, const char *token, Instance idle, Cycle *cycles) {
    const ValueReference vr_voltage = VR_VOLTAGE;
    double u = voltage_at(0.0);
    int ok;
    Instance c = instantiate(api, run_name, token);
    if (!c) {
        fprintf(stderr, "paper_protocol: %s returned NULL\n", function_names[F_INSTANTIATE]);
        return 0;
    }
    fprintf(stderr, "paper_protocol: reload: idle instance %p from the first load, %p after it\n",
            idle, c);
    if (c == idle) {
        fprintf(stderr, "paper_protocol: the reloaded library handed out the idle instance's "
                        "handle again\n");
        return 0;
    }
    ok = initialize(api, c, 1, STOP_TIME) &&
         check(set_reals(api, c, &vr_voltage, 1, &u), function_names[F_SET], 0.0) &&
         check(api->exit_init(c), function_names[F_EXIT_INIT], 0.0) && run(api, c, cycles) &&
         check(api->terminate(c), function_names[F_TERMINATE], STOP_TIME);
    api->free_instance(c);
    return ok;
}

int main(int argc, char **argv) {
    Api api;
    Cycle cycles[CYCLES] = {{0}};
    library lib;
    Instance idle;
    if (argc != 3) {
        fprintf(stderr, "usage: %s BINARY %s\n", argv[0],
                FMI_VERSION == 2 ? "GUID" : "INSTANTIATION_TOKEN");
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
