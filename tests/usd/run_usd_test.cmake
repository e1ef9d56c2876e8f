# Runs validate_usda.py with the usd-core venv's interpreter. A missing venv or usd-core is a
# failure with instructions, never a skip: CI has network to PyPI and scripts/setup.sh makes it.
# Run by ctest with -DPYTHON=<venv python> -DSCRIPT=<validate_usda.py> -DHAIRGEN=<binary>
# -DDATA=<repository data/> -DWORK=<scratch dir>.

if(NOT EXISTS "${PYTHON}")
  message(FATAL_ERROR
    "usd-core venv missing: ${PYTHON} does not exist.\n"
    "Run scripts/setup.sh (it makes build/venv with /usr/bin/python3 -m venv and installs "
    "tests/usd/requirements.txt from PyPI), or configure with -DHAIR_USD_PYTHON=<python with usd-core>.")
endif()
execute_process(COMMAND "${PYTHON}" -c "import pxr.Usd" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "usd-core is not importable by ${PYTHON}:\n${err}\n"
                      "Run scripts/setup.sh (network to PyPI needed).")
endif()
execute_process(COMMAND "${PYTHON}" "${SCRIPT}" --hairgen "${HAIRGEN}" --data "${DATA}" --work "${WORK}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "USD checks failed (exit ${rc})")
endif()
