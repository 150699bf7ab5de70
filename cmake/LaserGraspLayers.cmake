# Link-closure checks of the layers (docs/architecture.md): a library must never reach the
# libraries above it, however indirectly.

# The targets `target` links, directly or through the targets it links (names of CMake targets
# only; plain library files and generator expressions are left out).
function(lasergrasp_link_closure target out)
    set(seen "")
    set(queue ${target})
    while(queue)
        list(POP_FRONT queue current)
        if(NOT TARGET ${current})
            continue()
        endif()
        get_target_property(aliased ${current} ALIASED_TARGET)
        if(aliased)
            set(current ${aliased})
        endif()
        if(current IN_LIST seen)
            continue()
        endif()
        list(APPEND seen ${current})
        foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
            get_target_property(links ${current} ${property})
            if(links)
                list(APPEND queue ${links})
            endif()
        endforeach()
    endwhile()
    list(REMOVE_ITEM seen ${target})
    set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Fails the configure when `target` reaches any of the FORBIDDEN targets.
function(lasergrasp_forbid_links target)
    cmake_parse_arguments(ARG "" "" "FORBIDDEN" ${ARGN})
    lasergrasp_link_closure(${target} closure)
    foreach(forbidden IN LISTS ARG_FORBIDDEN)
        if(forbidden IN_LIST closure)
            message(FATAL_ERROR "${target} links ${forbidden}, which its layer must not reach "
                                "(docs/architecture.md, Layers)")
        endif()
    endforeach()
endfunction()
