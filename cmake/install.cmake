# `cmake --install` and `cpack -G DEB`: the binary, its bash completion and its man page.
include(GNUInstallDirs)
install(TARGETS r3dm-edit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The completion script comes from the built command's own subcommand table, so it cannot
# drift from the options the commands accept.
set(R3DM_COMPLETION ${CMAKE_BINARY_DIR}/completion/r3dm-edit)
add_custom_command(OUTPUT ${R3DM_COMPLETION}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/completion
  COMMAND $<TARGET_FILE:r3dm-edit> completion bash > ${R3DM_COMPLETION}
  DEPENDS r3dm-edit VERBATIM)
add_custom_target(r3dm_completion ALL DEPENDS ${R3DM_COMPLETION})
install(FILES ${R3DM_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

# The man page, from --help and --version with Debian's help2man (docs/dependencies.md).
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(R3DM_MAN ${CMAKE_BINARY_DIR}/man/r3dm-edit.1)
  add_custom_command(OUTPUT ${R3DM_MAN}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
    COMMAND ${HELP2MAN} --no-info --section=1
            "--name=declarative edit compiler for R3DM 3D map databases" --output=${R3DM_MAN}
            $<TARGET_FILE:r3dm-edit>
    DEPENDS r3dm-edit VERBATIM)
  add_custom_target(r3dm_man ALL DEPENDS ${R3DM_MAN})
  install(FILES ${R3DM_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found: no man page (./dev installs it)")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME r3dm-edit)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "declarative edit compiler for R3DM 3D map databases (OpenSceneGraph tiles)")
set(CPACK_PACKAGE_CONTACT "r3dm-edit maintainers <r3dm-edit@invalid>")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Runtime libraries (OSG with its osgDB plugins, GDAL, PROJ, tinyxml2, toml++, tinygltf) are
# declared by dpkg-shlibdeps from what the binary links; osgviewer is only needed by `view`.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "openscenegraph, bash-completion")
include(CPack)
