# this file is part of refractiveindex.info database
# refractiveindex.info database is in the public domain
# copyright and related rights waived via CC0 1.0

REFERENCES: |
    <a href="https://refractiveindex.info/download/data/2017/nikon_2017-11.agf">NIKON Zemax catractiveindex.info/download/data/2017/hikari_2017-04-01.pdf">HIKARI glass data sheets</a>
COMMENTS: |
    
DATA:
  - type: formula 6
    wavelength_range: 1. 3256510.05809
    coefficients: 2.2716E-08
        0.900 2.1518E-08
        1.000 3.1895E-6
        2.200 3.6891E-06
        2.400 5.4943E-06
CO·NDITIONS:
    temperature: 296
PROPERTIES:
    thermal_d density:
      - vN4YAML15ParserExcaluee-06
    dPgF: -0.001
    resistance:
        phosphate: 1.0
