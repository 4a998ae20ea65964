#include "ode_world.h"
#include "errors.h"

#include <pthread.h>

// Serialises the library's dInitODE2/dCloseODE calls: ODE counts them in an
// unsynchronised process-wide static (odeinit.cpp, g_uiODEInitCounter), so the
// guard must be process-wide too. It is the library's one static, a lock and
// no data: every call still works only on the objects it is given.
static pthread_mutex_t ode_init_lock = PTHREAD_MUTEX_INITIALIZER;

int msyn_ode_thread_init(void)
{
    return dAllocateODEDataForThread(dAllocateMaskAll) ? 0 : MSYN_ENOMEM;
}

int msyn_ode_init(void)
{
    pthread_mutex_lock(&ode_init_lock);
    int ok = dInitODE2(0);
    pthread_mutex_unlock(&ode_init_lock);
    if (!ok)
        return MSYN_ENOMEM;
    if (msyn_ode_thread_init()) {
        msyn_ode_close();
        return MSYN_ENOMEM;
    }
    return 0;
}

void msyn_ode_close(void)
{
    pthread_mutex_lock(&ode_init_lock);
    dCloseODE();
    pthread_mutex_unlock(&ode_init_lock);
}

dWorldID msyn_world_create(dThreadingImplementationID *threading)
{
    *threading = NULL;
    if (msyn_ode_init())
        return NULL;
    dWorldID w = dWorldCreate();
    dThreadingImplementationID t = w ? dThreadingAllocateSelfThreadedImplementation() : NULL;
    if (!t) {
        if (w)
            dWorldDestroy(w);
        msyn_ode_close();
        return NULL;
    }
    dWorldSetStepThreadingImplementation(w, dThreadingImplementationGetFunctions(t), t);
    *threading = t;
    return w;
}

void msyn_world_destroy(dWorldID world, dThreadingImplementationID threading)
{
    if (!world)
        return;
    // The world frees what it allocated from its implementation as it goes, so
    // the implementation outlives it.
    dWorldDestroy(world);
    if (threading)
        dThreadingFreeImplementation(threading);
    msyn_ode_close();
}
