# SPDX-License-Identifier: BSD-3-Clause
# The `docs` target: Doxygen over the public headers and the Markdown pages (README.md is the main page), HTML in
# <build>/docs/html. Any warning fails the target (FAIL_ON_WARNINGS: doxygen reports them all, then exits non-zero).
set(DOXYGEN_PROJECT_NAME "ompl_replan")
set(DOXYGEN_PROJECT_NUMBER "${PROJECT_VERSION}")
set(DOXYGEN_PROJECT_BRIEF "${PROJECT_DESCRIPTION}")
set(DOXYGEN_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set(DOXYGEN_USE_MDFILE_AS_MAINPAGE "${PROJECT_SOURCE_DIR}/README.md")
set(DOXYGEN_FILE_PATTERNS *.h *.md)
set(DOXYGEN_STRIP_FROM_PATH "${PROJECT_SOURCE_DIR}")
set(DOXYGEN_STRIP_FROM_INC_PATH "${PROJECT_SOURCE_DIR}/include")
set(DOXYGEN_IMAGE_PATH "${PROJECT_SOURCE_DIR}/docs/images")
# Every entity appears (documented or not); the warnings that remain are about what the comments say.
set(DOXYGEN_EXTRACT_ALL YES)
set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)
set(DOXYGEN_WARN_AS_ERROR FAIL_ON_WARNINGS)
set(DOXYGEN_EXCLUDE_SYMBOLS "*::detail" "*::detail::*")
# OMPL_CLASS_FORWARD(X) declares X and XPtr, as in OMPL's own Doxyfile.
set(DOXYGEN_MACRO_EXPANSION YES)
set(DOXYGEN_EXPAND_ONLY_PREDEF YES)
set(DOXYGEN_PREDEFINED "OMPL_CLASS_FORWARD(C)=class C; typedef std::shared_ptr<C> C##Ptr")
set(DOXYGEN_GENERATE_TREEVIEW YES)
set(DOXYGEN_QUIET YES)

doxygen_add_docs(docs
    "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/docs" "${PROJECT_SOURCE_DIR}/include/ompl_replan"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    COMMENT "Doxygen: HTML in ${CMAKE_CURRENT_BINARY_DIR}/html")
