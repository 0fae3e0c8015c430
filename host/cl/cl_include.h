/* irid: cl_include.h -- the one place the OpenCL headers are included. */
#ifndef IRID_CL_INCLUDE_H
#define IRID_CL_INCLUDE_H
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>
#endif
