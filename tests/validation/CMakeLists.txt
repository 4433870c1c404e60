set(VLIBS hfdib_run)
hfdib_add_test(NAME validation_couette LABEL validation SOURCES test_couette.cc LIBS ${VLIBS})
hfdib_add_test(NAME validation_poiseuille LABEL validation SOURCES test_poiseuille.cc LIBS ${VLIBS})
hfdib_add_test(NAME validation_taylor_green LABEL validation SOURCES test_taylor_green.cc LIBS ${VLIBS})
hfdib_add_test(NAME validation_cavity LABEL validation SOURCES test_cavity.cc LIBS ${VLIBS}
               FILTER "Cavity.Re100" TIMEOUT 900)
hfdib_add_test(NAME validation_cavity LABEL long SOURCES test_cavity.cc LIBS ${VLIBS}
               FILTER "Cavity.Re1000*" TIMEOUT 10800)
hfdib_add_test(NAME validation_channel LABEL validation SOURCES test_channel_inlet.cc LIBS ${VLIBS})
