# The Python client (client/python, `import creepd`): its pytest suite
# against the real creepd (Debian's python3-pytest), its installation into
# a venv from Debian packages only, and the example notebook of docs/,
# executed.  Labelled `sanitize`: under ASan they drive the sanitized daemon.
set(PY_ENV CREEPD_BINARY=$<TARGET_FILE:creepd> CREEPD_REPO=${PROJECT_SOURCE_DIR}
    MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1)
add_test(NAME python.client
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${PROJECT_SOURCE_DIR}/client/python/tests)
add_test(NAME python.install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_venv.sh ${PROJECT_SOURCE_DIR})
add_test(NAME python.notebook
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.py
                 ${PROJECT_SOURCE_DIR}/docs/python-client.ipynb)
foreach(t python.client python.install python.notebook)
  set_tests_properties(${t} PROPERTIES LABELS "sanitize" TIMEOUT 300 ENVIRONMENT "${PY_ENV}")
endforeach()
