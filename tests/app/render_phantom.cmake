# Renders the phantom headless and checks a real PNG of the requested size came out, and that
# it shows the head (bsr_png_check: lit, in colour, in the middle).
file(REMOVE "${OUT}")
execute_process(COMMAND "${EXE}" render --phantom --method bsr --size 160x120 --view 30,20
                        --out "${OUT}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bsr-viewer render failed (${rc}): ${err}")
endif()
if(NOT EXISTS "${OUT}")
  message(FATAL_ERROR "no PNG written at ${OUT}")
endif()
file(READ "${OUT}" header LIMIT 24 HEX)
# PNG signature, then the IHDR width (160 = 0xa0) and height (120 = 0x78).
if(NOT header MATCHES "^89504e470d0a1a0a0000000d49484452000000a000000078")
  message(FATAL_ERROR "not a 160x120 PNG: ${header}")
endif()
execute_process(COMMAND "${CHECK}" "${OUT}" --lit 0.08,0.40 --colours 20 --centred 0.08
                RESULT_VARIABLE crc OUTPUT_VARIABLE cout ERROR_VARIABLE cerr)
message("${cout}${cerr}")
if(NOT crc EQUAL 0)
  message(FATAL_ERROR "the picture does not show the phantom (bsr_png_check ${crc})")
endif()
